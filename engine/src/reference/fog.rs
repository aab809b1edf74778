//! D3D9 fog in f64, function for function `render/shaders/fog.wgsl`: the fog factor of a
//! mode at a fog coordinate, vertex fog from a camera-space position, table fog from a
//! fragment's depth or w, and the blend with FOGCOLOR.

use glam::{DVec3, DVec4};

use crate::fog::FogMode;
use crate::render_states::RenderStates;

/// `fog_factor`: the factor of `mode` at coordinate `d`, clamped to [0, 1]; LINEAR with
/// FOGSTART == FOGEND is 0 for vertex fog and a step at the start for table fog.
pub fn fog_factor(states: &RenderStates, mode: FogMode, d: f64, table: bool) -> f64 {
    let (start, end) = (f64::from(states.fog_start), f64::from(states.fog_end));
    let density = f64::from(states.fog_density);
    let f = match mode {
        FogMode::None => 1.0,
        FogMode::Exp => (-density * d).exp(),
        FogMode::Exp2 => (-(density * d).powi(2)).exp(),
        FogMode::Linear => {
            // fog.wgsl: the CPU's scale, 0 for START == END
            let scale = f64::from(crate::fog::linear_scale(states.fog_start, states.fog_end));
            if scale == 0.0 {
                if table && d < start {
                    1.0
                } else {
                    0.0
                }
            } else {
                (end - d) * scale
            }
        }
    };
    f.clamp(0.0, 1.0)
}

/// `vertex_fog`: from the camera-space `|z|`, or the eye distance with `range`.
pub fn vertex_fog(states: &RenderStates, mode: FogMode, range: bool, eye: DVec3) -> f64 {
    let d = if range { eye.length() } else { eye.z.abs() };
    fog_factor(states, mode, d, false)
}

/// `table_fog`: from the fragment's depth `z` (0..1), or its clip `w` when `from_w`.
pub fn table_fog(states: &RenderStates, mode: FogMode, from_w: bool, z: f64, w: f64) -> f64 {
    fog_factor(states, mode, if from_w { w } else { z }, true)
}

/// `apply_fog`: rgb = f rgb + (1 - f) FOGCOLOR.rgb, alpha unchanged.
pub fn apply_fog(states: &RenderStates, c: DVec4, f: f64) -> DVec4 {
    let fog = states.fog_color.as_dvec4().truncate();
    // WGSL mix(fog, c, f)
    (fog * (1.0 - f) + c.truncate() * f).extend(c.w)
}
