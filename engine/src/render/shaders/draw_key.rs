//! The pipeline state of an entity's [`DrawStates`]: blending, colour writes and the
//! stencil test as wgpu states, plus the per-draw values recorded with the draw (the blend
//! constant and the stencil reference). The alpha test and depth bias are shader code
//! ([`Variant::alpha_test`](super::Variant::alpha_test), `output.wgsl`).

use crate::draw_states::{BlendEquation, BlendFactor, BlendOp, DrawStates, StencilFace, StencilOp};
use crate::render_states::CompareFunc;

/// The stencil state of a draw: both faces (clockwise = D3D9's front = wgpu's front, as the
/// pipelines use `FrontFace::Cw`) and the 8-bit masks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StencilKey {
    /// Clockwise triangles.
    pub front: StencilFace,
    /// Counter-clockwise triangles (the `CCW_` states with TWOSIDEDSTENCILMODE, else `front`).
    pub back: StencilFace,
    /// STENCILMASK's low byte.
    pub read_mask: u8,
    /// STENCILWRITEMASK's low byte.
    pub write_mask: u8,
    /// STENCILREF's low byte (set per draw).
    pub reference: u8,
}

/// Everything of [`DrawStates`] that is pipeline or per-draw state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct DrawKey {
    /// Colour and alpha blend equations (`None`: no blending).
    pub blend: Option<(BlendEquation, BlendEquation)>,
    /// COLORWRITEENABLE (bit 0 red .. bit 3 alpha: wgpu's `ColorWrites` bits too).
    pub write_mask: u8,
    /// The stencil test (`None`: STENCILENABLE off).
    pub stencil: Option<StencilKey>,
    /// BLENDFACTOR's bits when a factor reads it (else zeros: equal keys for equal pipelines).
    pub blend_constant: [u32; 4],
}

impl Default for DrawKey {
    fn default() -> Self {
        Self::of(&DrawStates::default())
    }
}

impl DrawKey {
    /// The key of `s` (D3D9's rules applied: [`DrawStates::blend`]).
    pub fn of(s: &DrawStates) -> Self {
        let blend = s.blend();
        let reads = blend.is_some_and(|(c, a)| c.reads_constant() || a.reads_constant());
        let blend_constant = if reads {
            s.blend_factor.to_array().map(f32::to_bits)
        } else {
            [0; 4]
        };
        let stencil = s.stencil_enable.then_some(StencilKey {
            front: s.stencil,
            back: if s.two_sided_stencil_mode {
                s.ccw_stencil
            } else {
                s.stencil
            },
            read_mask: (s.stencil_mask & 0xff) as u8,
            write_mask: (s.stencil_write_mask & 0xff) as u8,
            reference: (s.stencil_ref & 0xff) as u8,
        });
        Self {
            blend,
            write_mask: s.color_write_enable & 0xf,
            stencil,
            blend_constant,
        }
    }

    /// This key without its per-draw dynamic values (the stencil reference and the blend
    /// constant, which draws set): what the pipeline itself depends on.
    pub fn without_dynamic(mut self) -> Self {
        if let Some(s) = self.stencil.as_mut() {
            s.reference = 0;
        }
        self.blend_constant = [0; 4];
        self
    }

    /// Whether the result of its draws depends on their order among opaque draws:
    /// stencil, no depth writes or partial colour writes (`z_write`: the draw's effective
    /// ZWRITEENABLE).
    pub fn order_dependent(&self, z_write: bool) -> bool {
        self.stencil.is_some() || !z_write || self.write_mask != 0xf
    }

    /// The key of the same draw in a mirrored view: its faces swap, so the two-sided
    /// stencil's front and back states do too.
    pub fn mirrored(mut self) -> Self {
        if let Some(s) = self.stencil.as_mut() {
            std::mem::swap(&mut s.front, &mut s.back);
        }
        self
    }

    /// Whether blending is on (the draw belongs to the transparent phase).
    pub fn blended(&self) -> bool {
        self.blend.is_some()
    }

    /// The colour target state of the main pass.
    pub fn color_target(&self, format: wgpu::TextureFormat) -> wgpu::ColorTargetState {
        wgpu::ColorTargetState {
            format,
            blend: self.blend.map(|(c, a)| wgpu::BlendState {
                color: component(c),
                alpha: component(a),
            }),
            write_mask: wgpu::ColorWrites::from_bits_truncate(u32::from(self.write_mask)),
        }
    }

    /// The stencil state (disabled without STENCILENABLE).
    pub fn stencil_state(&self) -> wgpu::StencilState {
        match self.stencil {
            None => wgpu::StencilState::default(),
            Some(s) => wgpu::StencilState {
                front: face(s.front),
                back: face(s.back),
                read_mask: u32::from(s.read_mask),
                write_mask: u32::from(s.write_mask),
            },
        }
    }

    /// The blend constant to set before the draw (`None`: no factor reads it).
    pub fn blend_constant(&self) -> Option<wgpu::Color> {
        let b = self.blend?;
        (b.0.reads_constant() || b.1.reads_constant()).then(|| {
            let c = self.blend_constant.map(|v| f64::from(f32::from_bits(v)));
            wgpu::Color {
                r: c[0],
                g: c[1],
                b: c[2],
                a: c[3],
            }
        })
    }
}

/// D3D9's compare function as wgpu's (the incoming value on the left in both).
pub fn compare(f: CompareFunc) -> wgpu::CompareFunction {
    match f {
        CompareFunc::Never => wgpu::CompareFunction::Never,
        CompareFunc::Less => wgpu::CompareFunction::Less,
        CompareFunc::Equal => wgpu::CompareFunction::Equal,
        CompareFunc::LessEqual => wgpu::CompareFunction::LessEqual,
        CompareFunc::Greater => wgpu::CompareFunction::Greater,
        CompareFunc::NotEqual => wgpu::CompareFunction::NotEqual,
        CompareFunc::GreaterEqual => wgpu::CompareFunction::GreaterEqual,
        CompareFunc::Always => wgpu::CompareFunction::Always,
    }
}

fn factor(f: BlendFactor) -> wgpu::BlendFactor {
    use wgpu::BlendFactor as W;
    match f {
        BlendFactor::Zero => W::Zero,
        BlendFactor::One => W::One,
        BlendFactor::SrcColor => W::Src,
        BlendFactor::InvSrcColor => W::OneMinusSrc,
        BlendFactor::SrcAlpha => W::SrcAlpha,
        BlendFactor::InvSrcAlpha => W::OneMinusSrcAlpha,
        BlendFactor::DestAlpha => W::DstAlpha,
        BlendFactor::InvDestAlpha => W::OneMinusDstAlpha,
        BlendFactor::DestColor => W::Dst,
        BlendFactor::InvDestColor => W::OneMinusDst,
        BlendFactor::SrcAlphaSat => W::SrcAlphaSaturated,
        BlendFactor::BlendFactor => W::Constant,
        BlendFactor::InvBlendFactor => W::OneMinusConstant,
        // resolved away by BlendEquation::resolve
        BlendFactor::BothSrcAlpha => W::SrcAlpha,
        BlendFactor::BothInvSrcAlpha => W::OneMinusSrcAlpha,
    }
}

fn component(e: BlendEquation) -> wgpu::BlendComponent {
    wgpu::BlendComponent {
        src_factor: factor(e.src),
        dst_factor: factor(e.dst),
        operation: match e.op {
            BlendOp::Add => wgpu::BlendOperation::Add,
            BlendOp::Subtract => wgpu::BlendOperation::Subtract,
            BlendOp::RevSubtract => wgpu::BlendOperation::ReverseSubtract,
            BlendOp::Min => wgpu::BlendOperation::Min,
            BlendOp::Max => wgpu::BlendOperation::Max,
        },
    }
}

fn face(f: StencilFace) -> wgpu::StencilFaceState {
    let op = |o: StencilOp| match o {
        StencilOp::Keep => wgpu::StencilOperation::Keep,
        StencilOp::Zero => wgpu::StencilOperation::Zero,
        StencilOp::Replace => wgpu::StencilOperation::Replace,
        StencilOp::IncrSat => wgpu::StencilOperation::IncrementClamp,
        StencilOp::DecrSat => wgpu::StencilOperation::DecrementClamp,
        StencilOp::Invert => wgpu::StencilOperation::Invert,
        StencilOp::Incr => wgpu::StencilOperation::IncrementWrap,
        StencilOp::Decr => wgpu::StencilOperation::DecrementWrap,
    };
    wgpu::StencilFaceState {
        compare: compare(f.func),
        fail_op: op(f.fail),
        depth_fail_op: op(f.z_fail),
        pass_op: op(f.pass),
    }
}
