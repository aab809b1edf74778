// The engine's shader interface, shared by every program (prepended to each program body).
// Its structs have #[repr(C)] twins in render/frame/raw.rs; keep both in step.
//
// Draws are instanced: each instance (one entity) has its transform, material index, mesh
// colour flags and light list in storage buffers, indexed by @builtin(instance_index).

const FLT_MAX: f32 = 3.40282347e38;
const FLT_MIN_POSITIVE: f32 = 1.17549435e-38;

// Frame.flags bits: the render states that change the lighting code path.
const STATE_LIGHTING: u32 = 1u;
const STATE_SPECULAR_ENABLE: u32 = 2u;
const STATE_LOCAL_VIEWER: u32 = 4u;
const STATE_NORMALIZE_NORMALS: u32 = 8u;

// Instance.flags bits: which vertex colour streams the mesh carries.
const HAS_COLOR1: u32 = 1u;
const HAS_COLOR2: u32 = 2u;

// Light.kind values.
const LIGHT_POINT: u32 = 1u;
const LIGHT_SPOT: u32 = 2u;
const LIGHT_DIRECTIONAL: u32 = 3u;

struct Frame {
    // camera from world (identity when instances are already in camera space)
    view_from_world: mat4x4<f32>,
    clip_from_world: mat4x4<f32>,
    // upper 3x3 of the inverse transpose of view_from_world (w row/column zero)
    normal_view_from_world: mat4x4<f32>,
    global_ambient: vec4<f32>,
    // width, height, 1/width, 1/height of the target in pixels
    viewport: vec4<f32>,
    light_count: u32,
    flags: u32,
    // 1 when the pixel-centre fix-up (D3D9 half-pixel offset) applies
    pixel_center_fixup: u32,
    // scene time in seconds (Ripple.vsh's c4.x)
    time: f32,
    // D3DRS_TEXTUREFACTOR (the texture stages' TFACTOR)
    texture_factor: vec4<f32>,
    // D3DRS_FOGCOLOR
    fog_color: vec4<f32>,
    // FOGSTART, FOGEND, FOGDENSITY, 0 (fog.wgsl)
    fog_params: vec4<f32>,
    // world from the instances' space (inverse view in camera-space mode, else the render
    // origin's translation): the vertex shaders' world bindings (vs_asm/bindings.rs)
    world_from_instance: mat4x4<f32>,
    // POINTSIZE, POINTSIZE_MIN, POINTSIZE_MAX, POINTSPRITEENABLE (points.wgsl)
    point: vec4<f32>,
    // POINTSCALE_A, _B, _C, POINTSCALEENABLE
    point_scale: vec4<f32>,
};

struct Instance {
    world_from_object: mat4x4<f32>,
    // upper 3x3 of the inverse transpose of world_from_object (w row/column zero)
    normal_from_object: mat4x4<f32>,
    material: u32,
    flags: u32,
    // effective material sources, 2 bits each: diffuse, specular, ambient, emissive
    // (0 material, 1 colour1, 2 colour2)
    sources: u32,
    // this instance's lights: light_indices[light_offset .. light_offset + light_count]
    light_offset: u32,
    light_count: u32,
    // index of this instance in the frame (written into G-buffer pixels)
    id: u32,
    // first vertex of the mesh in the shared vertex buffer
    base_vertex: u32,
    // SINCOS_* mode of the water programs
    sincos: u32,
    // this instance's wave sources: waves[wave_offset .. wave_offset + wave_count]
    wave_offset: u32,
    wave_count: u32,
    // this instance's texture stages: stage_params[stage_offset + stage]
    stage_offset: u32,
    // the mesh's extra texture-coordinate sets (1..=7) in texcoords, per vertex
    texcoord_base: u32,
    texcoord_sets: u32,
    // components of each set, 3 bits per set (set 0: 2): D3D9's padding for the transform
    texcoord_dims: u32,
    // this instance's vertex-shader constants: vs_constants[constant_offset ..]
    constant_offset: u32,
    _pad1: u32,
};

// One damped travelling wave in the instance's object space: a = (x, z, amplitude now,
// wavenumber), b = (phase now wrapped to [-pi, pi), spatial damping, 0, 0).
struct Wave {
    a: vec4<f32>,
    b: vec4<f32>,
};

struct MaterialData {
    diffuse: vec4<f32>,
    ambient: vec4<f32>,
    specular: vec4<f32>,
    emissive: vec4<f32>,
    power: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
};

struct Light {
    diffuse: vec4<f32>,
    specular: vec4<f32>,
    ambient: vec4<f32>,
    // camera space
    position: vec4<f32>,
    // camera space, unit length
    direction: vec4<f32>,
    range: f32,
    falloff: f32,
    att0: f32,
    att1: f32,
    att2: f32,
    cos_half_theta: f32,
    cos_half_phi: f32,
    kind: u32,
    // 0: no shadow map; else 1 + its index in `shadows` (shadow.wgsl)
    shadow: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
};

// A read-only storage buffer, not a uniform buffer: see FRAME_BINDING in frame/bindings.rs
// (lavapipe in Mesa 22 recompiles shaders whose loops branch on uniform-buffer values).
@group(0) @binding(0) var<storage, read> frame: Frame;
@group(0) @binding(1) var<storage, read> lights: array<Light>;
@group(0) @binding(2) var<storage, read> instances: array<Instance>;
@group(0) @binding(3) var<storage, read> materials: array<MaterialData>;
@group(0) @binding(4) var<storage, read> light_indices: array<u32>;
@group(0) @binding(5) var<storage, read> waves: array<Wave>;
// StageParams: sampling.wgsl (storage, not uniform: see FRAME_BINDING)
@group(0) @binding(6) var<storage, read> stage_params: array<StageParams>;
@group(0) @binding(7) var<storage, read> texcoords: array<vec4<f32>>;
// per-entity vertex-shader constants (ShaderConstants; storage, not uniform: see FRAME_BINDING)
@group(0) @binding(8) var<storage, read> vs_constants: array<vec4<f32>>;

struct VertexInput {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color1: vec4<f32>,
    @location(3) color2: vec4<f32>,
    @location(4) texcoord: vec2<f32>,
    @builtin(vertex_index) index: u32,
    @builtin(instance_index) instance: u32,
};

// The vertex probe's outputs: one point per vertex, two float targets (vs_probe/fs_probe).
struct ProbeOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) @interpolate(flat) color0: vec4<f32>,
    @location(1) @interpolate(flat) color1: vec4<f32>,
};

struct ProbeTargets {
    @location(0) color0: vec4<f32>,
    @location(1) color1: vec4<f32>,
};

// The material of the instance being drawn.
fn material_of(instance: u32) -> MaterialData {
    return materials[instances[instance].material];
}

// Clip-space position of an object-space point of `instance`.
fn clip_position(instance: u32, position: vec3<f32>) -> vec4<f32> {
    return frame.clip_from_world * (instances[instance].world_from_object * vec4<f32>(position, 1.0));
}

// The clip position of a pre-transformed (D3DFVF_XYZRHW) vertex: screen x, y in pixels of
// the target (D3D9 pixel centres at integers; d3d9_pixel_center shifts them), depth z
// clamped to [0, 1] (D3D9 does not clip them by z), w = 1 / rhw (1 for an rhw of 0 or
// below f32's smallest normal) so the varyings interpolate with weight rhw (wined3d, DXVK).
fn pretransformed_clip(p: vec3<f32>, rhw: f32) -> vec4<f32> {
    var w = 1.0;
    if (abs(rhw) >= FLT_MIN_POSITIVE) {
        w = clamp(1.0 / rhw, -FLT_MAX, FLT_MAX);
    }
    let ndc = vec3<f32>(p.x * 2.0 * frame.viewport.z - 1.0, 1.0 - p.y * 2.0 * frame.viewport.w, saturate(p.z));
    return clamp(vec4<f32>(ndc * w, w), vec4<f32>(-FLT_MAX), vec4<f32>(FLT_MAX));
}

// D3D9 samples pixels at integer coordinates, wgpu at +0.5: shift by half a pixel right
// and down, as Wine and DXVK do.
fn d3d9_pixel_center(clip: vec4<f32>) -> vec4<f32> {
    if (frame.pixel_center_fixup == 0u) {
        return clip;
    }
    return vec4<f32>(
        clip.x + clip.w * frame.viewport.z,
        clip.y - clip.w * frame.viewport.w,
        clip.z,
        clip.w,
    );
}

// Clip position of vertex `index` (counted from the mesh's first vertex) as a point
// covering texel (index % width, index / width) of the probe target, so each vertex's
// outputs land in their own texel.
fn probe_position(input: VertexInput) -> vec4<f32> {
    let index = input.index - instances[input.instance].base_vertex;
    let width = u32(frame.viewport.x);
    let x = f32(index % width) + 0.5;
    let y = f32(index / width) + 0.5;
    return vec4<f32>(x * frame.viewport.z * 2.0 - 1.0, 1.0 - y * frame.viewport.w * 2.0, 0.5, 1.0);
}

// Texture-coordinate set `set` of `input`'s vertex: set 0 from the vertex stream as
// (u, v, 0, 1), sets 1..7 from the mesh's extra sets; (0, 0, 0, 1) for a set it lacks.
// (`set` is a WGSL reserved word.)
fn vertex_texcoord(input: VertexInput, coord_set: u32) -> vec4<f32> {
    if (coord_set == 0u) {
        return vec4<f32>(input.texcoord, 0.0, 1.0);
    }
    let inst = instances[input.instance];
    if (coord_set > inst.texcoord_sets) {
        return vec4<f32>(0.0, 0.0, 0.0, 1.0);
    }
    let vertex = input.index - inst.base_vertex;
    return texcoords[inst.texcoord_base + vertex * inst.texcoord_sets + coord_set - 1u];
}
