//! The GPU forms of a frame: the `raw` structs of the frame block and the storage arrays,
//! made from the extracted frame and the batch (and nowhere else).

use glam::Mat4;

use crate::light::LightKind;
use crate::material::Material;
use crate::render::frame::batch::{Batch, Instance};
use crate::render::frame::bindings::FrameArrayData;
use crate::render::frame::extract::{normal_matrix, ExtractedFrame, ExtractedLight, ExtractedWave};
use crate::render::frame::raw::*;
use crate::render::frame::texture_staging::{DrawTexturing, TextureStaging};
use crate::render::resources::mesh_cache::MeshSlot;

/// The GPU forms of one frame: the frame block and the storage arrays prepare builds
/// (the light lists come from the batch as they are). Rebuilt every frame into the same
/// allocations.
#[derive(Default)]
pub struct FrameStaging {
    /// The frame block.
    pub frame: FrameRaw,
    /// The lights.
    pub lights: Vec<LightRaw>,
    /// The instance slots of the batch (unused slots zeroed).
    pub instances: Vec<InstanceRaw>,
    /// The materials.
    pub materials: Vec<MaterialRaw>,
    /// The wave sources.
    pub waves: Vec<WaveRaw>,
    /// The per-entity vertex-shader constant blocks.
    pub vs_constants: Vec<[f32; 4]>,
    /// The shadow maps' blocks.
    pub shadows: Vec<ShadowRaw>,
    /// The texture stages' blocks and where each draw's texturing data is.
    pub textures: TextureStaging,
}

impl FrameStaging {
    /// Builds the GPU forms of `frame` and `batch`; `slot` gives where the mesh of each
    /// draw (by index in `batch.draws`) is in the shared buffers.
    pub fn build(
        &mut self,
        frame: &ExtractedFrame,
        batch: &Batch,
        slot: impl Fn(usize) -> MeshSlot,
    ) {
        self.frame = frame_raw(frame);
        self.lights.clear();
        self.lights.extend(frame.lights.iter().map(light_raw));
        self.materials.clear();
        self.materials
            .extend(frame.materials.iter().map(material_raw));
        self.waves.clear();
        self.waves.extend(frame.waves.iter().map(wave_raw));
        self.vs_constants.clear();
        self.vs_constants.extend_from_slice(&frame.vs_constants);
        self.shadows.clear();
        self.shadows.extend_from_slice(&frame.shadows);
        self.textures.build(frame, batch, &slot);
        let textures = &self.textures.draws;
        instance_raws(
            batch,
            |d| (slot(d).base_vertex, textures[d]),
            &mut self.instances,
        );
    }

    /// The storage arrays' data this frame.
    pub fn arrays<'a>(&'a self, batch: &'a Batch) -> FrameArrayData<'a> {
        FrameArrayData {
            lights: &self.lights,
            instances: &self.instances,
            materials: &self.materials,
            light_indices: &batch.light_indices,
            waves: &self.waves,
            stage_params: &self.textures.stage_params,
            vs_constants: &self.vs_constants,
            shadows: &self.shadows,
        }
    }
}

/// The GPU instance array of `batch` into `out`: each draw's instances with their slot
/// index as id, the first vertex of the draw's mesh and where its texturing data is
/// (`draw_info`, by draw index); unused slots zeroed.
pub fn instance_raws(
    batch: &Batch,
    draw_info: impl Fn(usize) -> (u32, DrawTexturing),
    out: &mut Vec<InstanceRaw>,
) {
    out.clear();
    out.reserve(batch.instances.len());
    for (d, draw) in batch.draws.iter().enumerate() {
        // the unused slots before this draw
        out.resize(draw.instances.start as usize, InstanceRaw::default());
        let info = draw_info(d);
        let range = draw.instances.start as usize..draw.instances.end as usize;
        out.extend(
            batch.instances[range.clone()]
                .iter()
                .zip(range)
                .map(|(instance, id)| match instance {
                    Some(instance) => instance_raw(instance, id as u32, info),
                    None => InstanceRaw::default(),
                }),
        );
    }
    out.resize(batch.instances.len(), InstanceRaw::default());
}

/// Column-major array form of a matrix.
fn mat(m: &Mat4) -> [[f32; 4]; 4] {
    m.to_cols_array_2d()
}

/// The frame block. With camera-space instances the view is already in each instance.
fn frame_raw(frame: &ExtractedFrame) -> FrameRaw {
    let (view, normal_view) = if frame.camera_space_instances {
        (Mat4::IDENTITY, Mat4::IDENTITY)
    } else {
        (
            frame.view_from_world,
            Mat4::from_mat3(normal_matrix(&frame.view_from_world)),
        )
    };
    let states = &frame.states;
    let flags = [
        (states.lighting, STATE_LIGHTING),
        (states.specular_enable, STATE_SPECULAR_ENABLE),
        (states.local_viewer, STATE_LOCAL_VIEWER),
        (states.normalize_normals, STATE_NORMALIZE_NORMALS),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .fold(0, |acc, (_, bit)| acc | bit);
    let (width, height) = (frame.width as f32, frame.height as f32);
    FrameRaw {
        view_from_world: mat(&view),
        clip_from_world: mat(&(frame.clip_from_view * view)),
        normal_view_from_world: mat(&normal_view),
        global_ambient: states.ambient.to_array(),
        viewport: [width, height, 1.0 / width, 1.0 / height],
        light_count: frame.lights.len() as u32,
        flags,
        pixel_center_fixup: frame.pixel_center_fixup as u32,
        time: frame.time as f32,
        texture_factor: states.texture_factor.to_array(),
        fog_color: states.fog_color.to_array(),
        fog_params: [
            states.fog_start,
            states.fog_end,
            states.fog_density,
            crate::fog::linear_scale(states.fog_start, states.fog_end),
        ],
        world_from_instance: mat(&frame.world_from_instance),
        point: [
            states.points.size,
            states.points.size_min,
            states.points.size_max,
            f32::from(u8::from(states.points.sprite_enable)),
        ],
        point_scale: [
            states.points.scale_a,
            states.points.scale_b,
            states.points.scale_c,
            f32::from(u8::from(states.points.scale_enable)),
        ],
    }
}

/// GPU form of a light.
fn light_raw(light: &ExtractedLight) -> LightRaw {
    LightRaw {
        diffuse: light.diffuse.to_array(),
        specular: light.specular.to_array(),
        ambient: light.ambient.to_array(),
        position: light.position.extend(1.0).to_array(),
        direction: light.direction.extend(0.0).to_array(),
        range: light.range,
        falloff: light.falloff,
        att0: light.attenuation[0],
        att1: light.attenuation[1],
        att2: light.attenuation[2],
        cos_half_theta: light.cos_half_theta,
        cos_half_phi: light.cos_half_phi,
        // D3DLIGHTTYPE values
        kind: match light.kind {
            LightKind::Point => 1,
            LightKind::Spot => 2,
            LightKind::Directional => 3,
        },
        shadow: light.shadow,
        _pad: [0; 3],
    }
}

/// GPU form of a material.
fn material_raw(m: &Material) -> MaterialRaw {
    MaterialRaw {
        diffuse: m.diffuse.to_array(),
        ambient: m.ambient.to_array(),
        specular: m.specular.to_array(),
        emissive: m.emissive.to_array(),
        power: m.power,
        _pad: [0; 3],
    }
}

/// GPU form of a wave source.
fn wave_raw(w: &ExtractedWave) -> WaveRaw {
    WaveRaw {
        a: [w.position.x, w.position.y, w.amplitude, w.wavenumber],
        b: [w.phase, w.spatial_damping, 0.0, 0.0],
    }
}

/// GPU form of an instance in slot `id` of a draw whose mesh starts at `base_vertex`.
fn instance_raw(
    instance: &Instance,
    id: u32,
    (base_vertex, t): (u32, DrawTexturing),
) -> InstanceRaw {
    let colors = |on, bit| if on { bit } else { 0 };
    InstanceRaw {
        world_from_object: mat(&instance.instance_from_object),
        normal_from_object: mat(&Mat4::from_mat3(instance.normal_from_object)),
        material: instance.material,
        flags: colors(instance.has_color1, HAS_COLOR1) | colors(instance.has_color2, HAS_COLOR2),
        sources: instance.sources,
        light_offset: instance.light_offset,
        light_count: instance.light_count,
        id,
        base_vertex,
        sincos: instance.sincos.index(),
        wave_offset: instance.wave_offset,
        wave_count: instance.wave_count,
        stage_offset: t.stage_offset,
        texcoord_base: t.texcoord_base,
        texcoord_sets: t.texcoord_sets,
        texcoord_dims: t.texcoord_dims,
        constant_offset: instance.constant_offset,
        _pad: 0,
    }
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use glam::{Mat3, Vec3, Vec4};

    use super::*;
    use crate::mesh::MeshData;
    use crate::program_library::SourceHash;
    use crate::render::frame::batch::DrawItem;
    use crate::render::shaders::pipelines::PipelineKey;
    use crate::render::shaders::Features;
    use crate::render_states::RenderStates;
    use crate::water::SinCos;

    fn instance(material: u32) -> Instance {
        Instance {
            instance_from_object: Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0)),
            normal_from_object: Mat3::from_diagonal(Vec3::new(1.0, 2.0, 4.0)),
            material,
            has_color1: true,
            has_color2: false,
            sources: 0b01,
            light_offset: 3,
            light_count: 2,
            sincos: SinCos::Native,
            wave_offset: 5,
            wave_count: 1,
            constant_offset: 7,
        }
    }

    /// Slots outside every draw are zero; drawn slots carry their slot index as id and the
    /// base vertex of their own draw's mesh.
    #[test]
    fn instance_array_fills_ids_base_vertices_and_holes() {
        let key = PipelineKey::main(
            SourceHash(0),
            Features::ALL,
            Default::default(),
            &RenderStates::default(),
            crate::fog::FogSource::Off,
        );
        let mesh = Arc::new(MeshData::new(Vec::new(), Vec::new(), false, false));
        let draw = |instances| DrawItem {
            key,
            mesh: mesh.clone(),
            texture_set: 0,
            instances,
        };
        let batch = Batch {
            instances: vec![
                Some(instance(0)),
                None,
                Some(instance(1)),
                Some(instance(2)),
                None,
            ],
            draws: vec![draw(0..1), draw(2..4)],
            ..Default::default()
        };
        let mut out = vec![InstanceRaw::default(); 9];
        instance_raws(&batch, |d| ([10, 20][d], Default::default()), &mut out);
        assert_eq!(out.len(), 5);
        assert_eq!(out[1], InstanceRaw::default());
        assert_eq!(out[4], InstanceRaw::default());
        for (slot, material, base_vertex) in [(0, 0, 10), (2, 1, 20), (3, 2, 20)] {
            let raw = out[slot];
            assert_eq!(
                (raw.id, raw.material, raw.base_vertex),
                (slot as u32, material, base_vertex)
            );
            assert_eq!(raw.flags, HAS_COLOR1);
            assert_eq!(raw.sincos, SinCos::Native.index());
            assert_eq!(raw.world_from_object[3], [1.0, 2.0, 3.0, 1.0]);
            assert_eq!(raw.normal_from_object[2], [0.0, 0.0, 4.0, 0.0]);
            assert_eq!(raw.normal_from_object[3], [0.0, 0.0, 0.0, 1.0]);
            let lists = (raw.sources, raw.light_offset, raw.light_count);
            assert_eq!(lists, (0b01, 3, 2));
            assert_eq!((raw.wave_offset, raw.wave_count), (5, 1));
        }
    }

    /// Light kinds become D3DLIGHTTYPE values; position w is 1, direction w 0.
    #[test]
    fn lights_encode_d3d_types() {
        for (kind, code) in [
            (LightKind::Point, 1),
            (LightKind::Spot, 2),
            (LightKind::Directional, 3),
        ] {
            let light = ExtractedLight {
                entity: hecs::Entity::DANGLING,
                kind,
                diffuse: Vec4::ONE,
                specular: Vec4::ZERO,
                ambient: Vec4::ZERO,
                position: Vec3::new(1.0, 2.0, 3.0),
                direction: Vec3::Z,
                range: 4.0,
                falloff: 1.0,
                attenuation: [1.0, 0.5, 0.25],
                cos_half_theta: 0.9,
                cos_half_phi: 0.8,
                shadow: 0,
            };
            let raw = light_raw(&light);
            assert_eq!(raw.kind, code);
            assert_eq!(raw.position, [1.0, 2.0, 3.0, 1.0]);
            assert_eq!(raw.direction, [0.0, 0.0, 1.0, 0.0]);
            assert_eq!((raw.att0, raw.att1, raw.att2), (1.0, 0.5, 0.25));
        }
    }
}
