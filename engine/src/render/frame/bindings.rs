//! Bind group 0 of every engine program: the frame block at binding 0 and one
//! [`StorageArray`] per line of the `frame_arrays!` table below. The layout, the bind group,
//! the per-frame data and the upload are all generated from that one table, so adding an
//! array is one line there (plus its `var<storage>` in `interface.wgsl`, which a test checks).

use crate::render::frame::raw::{
    FrameRaw, InstanceRaw, LightRaw, MaterialRaw, ShadowRaw, StageParamsRaw, WaveRaw,
};
use crate::render::frame::storage_array::{StorageArray, Upload};

/// Binding of the frame block ([`FrameRaw`]): a read-only **storage** buffer, not a uniform
/// buffer. Mesa 22's lavapipe (Debian 12's, this project's CPU device) re-specialises a
/// shader on every pipeline bind when a uniform-buffer value decides a branch inside a loop
/// (its "inlined uniforms"), and keeps every compiled copy until the device is destroyed:
/// the frame's flags did, so each frame compiled each lit pipeline again and the process
/// grew by about 0.3 MB per frame (found by the peer comparison, `peers/README.md`). Storage
/// buffers are never inlined; the reads are the same.
pub const FRAME_BINDING: u32 = 0;

macro_rules! frame_arrays {
    ($( $(#[$doc:meta])* $field:ident: $ty:ty = binding $binding:literal, initial $initial:literal; )*) => {
        /// The storage arrays of bind group 0.
        pub struct FrameArrays {
            $( $(#[$doc])* pub $field: StorageArray<$ty>, )*
        }

        /// One frame's contents of every array (a struct literal, so none can be left out).
        #[derive(Clone, Copy)]
        pub struct FrameArrayData<'a> {
            $( $(#[$doc])* pub $field: &'a [$ty], )*
        }

        /// What each array's upload did this frame.
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct FrameArrayUploads {
            $( $(#[$doc])* pub $field: Upload, )*
        }

        impl FrameArrays {
            /// Every array: (binding, label, element size in bytes), in table order.
            pub const TABLE: &'static [(u32, &'static str, usize)] = &[
                $( ($binding, stringify!($field), std::mem::size_of::<$ty>()), )*
            ];

            /// Every array at its initial capacity.
            pub fn new(device: &wgpu::Device) -> Self {
                Self {
                    $( $field: StorageArray::new(device, stringify!($field), $binding, $initial), )*
                }
            }

            /// Uploads every array's changes (see [`StorageArray::upload`]).
            pub fn upload(
                &mut self,
                device: &wgpu::Device,
                queue: &wgpu::Queue,
                data: FrameArrayData<'_>,
            ) -> FrameArrayUploads {
                FrameArrayUploads {
                    $( $field: self.$field.upload(device, queue, data.$field), )*
                }
            }

            /// The bind-group entries of every array.
            pub fn entries(&self) -> Vec<wgpu::BindGroupEntry<'_>> {
                vec![$( self.$field.entry(), )*]
            }
        }

        impl FrameArrayUploads {
            /// Whether any buffer was replaced (the bind group must be rebuilt).
            pub fn any_grew(&self) -> bool {
                false $( || self.$field.grew )*
            }
        }
    };
}

frame_arrays! {
    /// Lights of the frame, in camera space.
    lights: LightRaw = binding 1, initial 8;
    /// One per drawn entity.
    instances: InstanceRaw = binding 2, initial 64;
    /// The frame's distinct materials.
    materials: MaterialRaw = binding 3, initial 16;
    /// Per-instance light lists (indices into `lights`).
    light_indices: u32 = binding 4, initial 256;
    /// Wave sources of every water entity (at most `WaterWaves::MAX_SOURCES` each).
    waves: WaveRaw = binding 5, initial 16;
    /// The texture stages of every texture set (sampler blocks).
    stage_params: StageParamsRaw = binding 6, initial 8;
    /// The per-entity vertex-shader constants (`ShaderConstants`), one block per entity.
    vs_constants: [f32; 4] = binding 8, initial 16;
    /// The shadow maps' blocks (`shadow.wgsl`, `SHADOWS` only).
    shadows: ShadowRaw = binding 9, initial 1;
}

/// Binding of the meshes' extra texture-coordinate sets (1..=7): the mesh cache's storage
/// buffer of `vec4<f32>`, uploaded once per mesh like the vertices (not a frame array).
pub const MESH_TEXCOORDS_BINDING: u32 = 7;

/// Binding of the shadow maps (`texture_depth_2d_array`, `shadow.wgsl`; a 1 x 1 dummy in
/// views without shadows and in the shadow passes themselves).
pub const SHADOW_MAPS_BINDING: u32 = 10;

/// Binding of the shadow maps' comparison sampler (LESS_EQUAL, linear, clamped).
pub const SHADOW_SAMPLER_BINDING: u32 = 11;

/// The bind group layout of group 0 and the pipeline layouts: untextured (group 0 only)
/// and one per texture stage count (group 1 from the texture cache).
pub struct Layouts {
    /// Group 0: frame block; light, instance, material, light-index, wave, stage and
    /// texcoord storage.
    pub frame: wgpu::BindGroupLayout,
    /// The pipeline layout of untextured programs.
    pub pipeline: wgpu::PipelineLayout,
    /// The pipeline layouts of textured programs by (stage count, cube-stage bits), made
    /// on first use.
    pub textured: rustc_hash::FxHashMap<(u8, u8), wgpu::PipelineLayout>,
}

impl Layouts {
    /// Creates group 0's layout from the table and the untextured pipeline layout.
    pub fn new(device: &wgpu::Device) -> Self {
        let frame = FrameBindings::layout(device);
        let pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("engine"),
            bind_group_layouts: &[Some(&frame)],
            immediate_size: 0,
        });
        Self {
            frame,
            pipeline,
            textured: Default::default(),
        }
    }

    /// The pipeline layout of `texturing` (untextured: group 0 only; else group 1 from the
    /// texture cache's layout of its stage count and cube stages).
    pub fn for_texturing(
        &mut self,
        device: &wgpu::Device,
        textures: &mut crate::render::resources::texture_cache::TextureCache,
        texturing: crate::render::frame::texture_sets::Texturing,
    ) -> &wgpu::PipelineLayout {
        if texturing.stages == 0 {
            return &self.pipeline;
        }
        let key = (texturing.stages, texturing.cube);
        let frame = &self.frame;
        self.textured.entry(key).or_insert_with(|| {
            let group = textures.layout(device, key.0, key.1);
            device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("engine textured"),
                bind_group_layouts: &[Some(frame), Some(group)],
                immediate_size: 0,
            })
        })
    }
}

/// The GPU side of bind group 0: the frame block and the storage arrays.
pub struct FrameBindings {
    /// The frame block (per-frame constants, a read-only storage buffer).
    pub frame: wgpu::Buffer,
    /// The storage arrays.
    pub arrays: FrameArrays,
}

impl FrameBindings {
    /// The uniform and every array at its initial size.
    pub fn new(device: &wgpu::Device) -> Self {
        Self {
            frame: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("frame"),
                size: std::mem::size_of::<FrameRaw>() as u64,
                usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            arrays: FrameArrays::new(device),
        }
    }

    /// The layout of group 0, built from the table.
    pub fn layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
        let vf = wgpu::ShaderStages::VERTEX_FRAGMENT;
        let buffer = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: vf,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let mut entries = vec![
            buffer(
                FRAME_BINDING,
                wgpu::BufferBindingType::Storage { read_only: true },
            ),
            buffer(
                MESH_TEXCOORDS_BINDING,
                wgpu::BufferBindingType::Storage { read_only: true },
            ),
        ];
        entries.extend(FrameArrays::TABLE.iter().map(|&(binding, _, _)| {
            buffer(
                binding,
                wgpu::BufferBindingType::Storage { read_only: true },
            )
        }));
        entries.push(wgpu::BindGroupLayoutEntry {
            binding: SHADOW_MAPS_BINDING,
            visibility: vf,
            ty: wgpu::BindingType::Texture {
                sample_type: wgpu::TextureSampleType::Depth,
                view_dimension: wgpu::TextureViewDimension::D2Array,
                multisampled: false,
            },
            count: None,
        });
        entries.push(wgpu::BindGroupLayoutEntry {
            binding: SHADOW_SAMPLER_BINDING,
            visibility: vf,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
            count: None,
        });
        device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("frame"),
            entries: &entries,
        })
    }

    /// The bind group of the current buffers, the mesh cache's texture-coordinate buffer
    /// and the shadow maps' view and sampler (rebuild after any array grew, the mesh
    /// buffers were replaced or the shadow maps changed).
    pub fn bind_group(
        &self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        mesh_texcoords: &wgpu::Buffer,
        (shadow_maps, shadow_sampler): (&wgpu::TextureView, &wgpu::Sampler),
    ) -> wgpu::BindGroup {
        let mut entries = vec![
            wgpu::BindGroupEntry {
                binding: FRAME_BINDING,
                resource: self.frame.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: MESH_TEXCOORDS_BINDING,
                resource: mesh_texcoords.as_entire_binding(),
            },
        ];
        entries.extend(self.arrays.entries());
        entries.push(wgpu::BindGroupEntry {
            binding: SHADOW_MAPS_BINDING,
            resource: wgpu::BindingResource::TextureView(shadow_maps),
        });
        entries.push(wgpu::BindGroupEntry {
            binding: SHADOW_SAMPLER_BINDING,
            resource: wgpu::BindingResource::Sampler(shadow_sampler),
        });
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("frame"),
            layout,
            entries: &entries,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::shaders::{validate_variant, Variant};

    /// The table and `interface.wgsl` agree: every array is a `var<storage, read>` of group
    /// 0 at its binding, named as its field, with the Rust element's size as its stride;
    /// binding 0 is the frame block (read-only storage); and nothing else is bound.
    #[test]
    fn table_matches_interface_wgsl() {
        let library = crate::ProgramLibrary::new();
        let source = library.get(crate::ShaderProgram::FIXED_FUNCTION.0).unwrap();
        for shadows in [false, true] {
            let variant = Variant {
                shadows,
                ..Variant::default()
            };
            check_bindings(&validate_variant(source, variant).unwrap(), shadows);
        }
    }

    /// [`table_matches_interface_wgsl`] for one module (`shadows`: the `SHADOWS` variant,
    /// which alone declares the shadow array, maps and sampler).
    fn check_bindings(module: &naga::Module, shadows: bool) {
        let mut layouter = naga::proc::Layouter::default();
        layouter.update(module.to_ctx()).unwrap();
        let mut bound = 0;
        for (_, var) in module.global_variables.iter() {
            let Some(binding) = &var.binding else {
                continue;
            };
            assert_eq!(binding.group, 0);
            bound += 1;
            let name = var.name.as_deref().unwrap_or("");
            if binding.binding == FRAME_BINDING {
                assert_eq!(
                    var.space,
                    naga::AddressSpace::Storage {
                        access: naga::StorageAccess::LOAD
                    },
                    "{name}"
                );
                assert_eq!(
                    layouter[var.ty].size as usize,
                    std::mem::size_of::<FrameRaw>()
                );
                continue;
            }
            if binding.binding == MESH_TEXCOORDS_BINDING {
                assert_eq!(name, "texcoords");
                continue;
            }
            if binding.binding == SHADOW_MAPS_BINDING || binding.binding == SHADOW_SAMPLER_BINDING {
                assert!(shadows, "{name} outside SHADOWS");
                continue;
            }
            let &(_, label, size) = FrameArrays::TABLE
                .iter()
                .find(|(b, _, _)| *b == binding.binding)
                .unwrap_or_else(|| {
                    panic!(
                        "WGSL binding {} ({name}) is not in the table",
                        binding.binding
                    )
                });
            assert_eq!(label, name);
            assert!(
                matches!(var.space, naga::AddressSpace::Storage { .. }),
                "{name}"
            );
            let naga::TypeInner::Array { stride, .. } = module.types[var.ty].inner else {
                panic!("{name} is not an array");
            };
            assert_eq!(stride as usize, size, "{name}: WGSL stride vs Rust size");
        }
        // without SHADOWS: no shadow array, maps or sampler
        let expected = if shadows {
            2 + FrameArrays::TABLE.len() + 2
        } else {
            2 + FrameArrays::TABLE.len() - 1
        };
        assert_eq!(bound, expected);
    }
}
