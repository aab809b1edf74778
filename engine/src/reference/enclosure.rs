//! An honest bound for [`super::light_vertex`]: intervals that enclose every value an f32 GPU
//! may output for a vertex, from the f64 reference's exact inputs widened by what the f32
//! path rounds (matrix products, the CPU's f32 normal matrices and light transforms, every
//! shader operation: [`super::interval`]).
//!
//! Where an input lies within rounding of a discontinuity (a light's range, the spot cone
//! edges, N.L = 0 switching specular on, N.H = 0 with power 0, the attenuation floor, a
//! matrix at the edge of singular, a vector that may be zero) the enclosure holds both
//! sides' values and the [`Edge`] is recorded, so a test can count those cases apart from
//! the ones the bound (about the condition number times 2^-24) governs.

use glam::{DMat3, DMat4, DVec3, DVec4, Vec4Swizzles};

use super::interval::{IVec3, Interval, U, ULPS_PER_OP};
use super::lighting::{RefLight, RefVertex, FLT_MAX, FLT_MIN_POSITIVE};
use crate::light::LightKind;
use crate::material::{Material, MaterialSource};
use crate::render_states::RenderStates;

/// A discontinuity an input lay within rounding of (the enclosure holds both sides).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Edge {
    /// d at the light's range (lit at d <= range).
    Range,
    /// rho at cos(theta/2) with theta = phi (the factor jumps 0 -> 1).
    InnerCone,
    /// rho at cos(phi/2) with falloff <= 0 (the factor jumps 0 -> 1).
    OuterCone,
    /// The attenuation denominator at f32's smallest normal (1/denom vs FLT_MAX).
    AttenuationFloor,
    /// N.L at 0: specular switches on.
    NormalDotLight,
    /// N.H at 0 with power 0: pow(N.H, 0) = 1 switches on.
    NormalDotHalf,
    /// The world matrix at the edge of singular: inverse transpose or the matrix itself.
    SingularMatrix,
    /// A vector the shader normalises may be zero.
    ZeroVector,
    /// The camera-space position or normal (or a product on the way to it) lies outside
    /// f32's range: the GPU cannot represent the input, any saturated output is accepted.
    Overflow,
    /// A texture sample within rounding of a POINT texel edge (either texel accepted).
    TexelEdge,
    /// A denormal f32 input the GPU may flush to zero (Vulkan and WGSL allow it): the
    /// results for it and for zero are both accepted (a projective divisor of 1e-40).
    DenormalFlush,
    /// A texture sample's LOD within the implementation's tolerance of a mip or mag/min
    /// switch (either side accepted).
    MipSwitch,
    /// Texture coordinates beyond f32's resolution at the sample (|u| x size past 2^20
    /// texels, a footprint below the coordinate's last bit, or NaN): the texel read is
    /// unspecified, any value within the texture's range is accepted.
    CoordinatePrecision,
    /// wgpu's anisotropic filter (D3D9 ANISOTROPIC with MAXANISOTROPY > 1 and MIPFILTER
    /// LINEAR): implementation-defined, any value within the texture's range is accepted.
    Anisotropic,
    /// A shader result that a 1e-6 relative change of its inputs moves by more than 1e-5
    /// (cancellation, a cnd / cmp at its threshold): f32 and f64 may part ways, any value
    /// within the output's range is accepted.
    IllConditioned,
}

/// The f32 path's error in one vertex's camera-space inputs.
#[derive(Clone, Copy, Debug)]
pub struct VertexError {
    /// Radius of the camera-space position, per component.
    pub position: DVec3,
    /// Radius of the camera-space normal, per component.
    pub normal: DVec3,
    /// The other side's normal when the world matrix is at the edge of singular.
    pub singular_normal: Option<DVec3>,
    /// Some product of the f32 path (position or normal, term by term) passes f32's range:
    /// the GPU cannot represent the input ([`Edge::Overflow`]).
    pub overflow: bool,
}

/// |x| if a GPU may flush it to zero (below f32's smallest normal), else 0.
fn flushable(x: f64) -> f64 {
    if x.abs() < super::interval::FLUSH {
        x.abs()
    } else {
        0.0
    }
}

/// Entry by entry magnitudes of a matrix.
fn abs4(m: &DMat4) -> DMat4 {
    DMat4::from_cols_array(&m.to_cols_array().map(f64::abs))
}

fn abs3(m: &DMat3) -> DMat3 {
    DMat3::from_cols_array(&m.to_cols_array().map(f64::abs))
}

/// The entries a flush may zero, as magnitudes (others 0).
fn flushable4(m: &DMat4) -> DMat4 {
    DMat4::from_cols_array(&m.to_cols_array().map(flushable))
}

fn flushable3(m: &DMat3) -> DMat3 {
    DMat3::from_cols_array(&m.to_cols_array().map(flushable))
}

/// The matrices one instance is drawn with, in f64.
#[derive(Clone, Copy, Debug)]
pub struct GpuMatrices {
    /// The view (relative to the render origin) whose magnitudes size the rounding.
    pub view: DMat4,
    /// The world matrix (relative to the render origin) whose magnitudes size the rounding.
    pub world: DMat4,
    /// The f32 view the shader applies (identity for camera-space instances).
    pub frame_view: DMat4,
    /// The f32 instance matrix the shader applies (the world matrix, or the CPU's f32
    /// product view * world for camera-space instances).
    pub instance: DMat4,
}

/// The f32 path's error for one object-space vertex drawn with `m`: `object_position` /
/// `object_normal` the mesh's, `exact_normal` the reference's camera-space normal.
///
/// The GPU's normal matrices are the CPU's (`normal_matrix` of the view and of the world
/// matrix, each in f64 from the f32 matrix, then rounded), applied in f32: their f64
/// product is the centre of the GPU's normal. Where it differs from the reference's normal
/// (the reference inverts the f64 product view * world, the CPU each factor; for a matrix
/// at the edge of singular one side may take the inverse and the other the matrix itself)
/// both are accepted ([`Edge::SingularMatrix`]).
pub fn vertex_error(
    m: &GpuMatrices,
    object_position: DVec3,
    object_normal: DVec3,
    exact_normal: DVec3,
) -> VertexError {
    use crate::render::frame::extract::normal_matrix as cpu_normal_matrix;
    let steps = 8.0 * ULPS_PER_OP * U; // two matrix products of 4 terms, and the casts
    let p = object_position.abs().extend(1.0);
    let (v_abs, w_abs) = (abs4(&m.view), abs4(&m.world));
    let position_magnitude = (v_abs * (w_abs * p)).xyz();
    // A GPU may flush subnormal inputs and results to zero: a subnormal coordinate or
    // matrix entry may count as 0, so its whole contribution is uncertain, and every
    // product may lose FLUSH.
    let p_flushed = glam::DVec4::from_array(p.to_array().map(flushable));
    let flushed =
        v_abs * (flushable4(&w_abs) * p + w_abs * p_flushed) + flushable4(&v_abs) * (w_abs * p);
    let flush_per_op = DVec3::splat(64.0 * super::interval::FLUSH);
    let position = steps * position_magnitude + flushed.xyz() + flush_per_op;
    let nw = cpu_normal_matrix(&m.instance.as_mat4()).as_dmat3();
    let nv = cpu_normal_matrix(&m.frame_view.as_mat4()).as_dmat3();
    let gpu_normal = nv * (nw * object_normal);
    let (nv_abs, nw_abs, n_abs) = (abs3(&nv), abs3(&nw), object_normal.abs());
    let magnitude = nv_abs * (nw_abs * n_abs);
    let n_flushed = nv_abs
        * (flushable3(&nw) * n_abs + nw_abs * DVec3::from_array(n_abs.to_array().map(flushable)))
        + flushable3(&nv) * (nw_abs * n_abs);
    // the f64 inverses' rounding (condition number x 2^-53) is far below the f32 casts'
    let normal = steps * 2.0 * magnitude + n_flushed + flush_per_op;
    let apart = (gpu_normal - exact_normal).abs();
    let singular_normal = apart
        .cmpgt(normal + 1e-9 * exact_normal.abs())
        .any()
        .then_some(gpu_normal);
    let limit = FLT_MAX * 0.5;
    let overflow = position_magnitude.max_element() > limit
        || magnitude.max_element() > limit
        || !(position_magnitude.is_finite() && magnitude.is_finite());
    VertexError {
        position,
        normal,
        singular_normal,
        overflow,
    }
}

/// The enclosure of one vertex's outputs and the edges it met.
#[derive(Clone, Debug)]
pub struct Enclosure {
    /// Saturated colour0 (diffuse), per channel.
    pub color0: [Interval; 4],
    /// Saturated colour1 (specular), per channel.
    pub color1: [Interval; 4],
    /// Discontinuities an input lay within rounding of.
    pub edges: Vec<Edge>,
}

type IVec4 = [Interval; 4];

/// An f32 input as the GPU may see it: exact, or 0 when subnormal (flushed).
fn input(x: f64) -> Interval {
    if x.abs() < super::interval::FLUSH {
        return Interval::new(x.min(0.0), x.max(0.0));
    }
    Interval::point(x)
}

fn point4(c: DVec4) -> IVec4 {
    c.to_array().map(input)
}

fn add4(a: IVec4, b: IVec4) -> IVec4 {
    [0, 1, 2, 3].map(|i| (a[i] + b[i]).finite())
}

fn mul4(a: IVec4, b: IVec4) -> IVec4 {
    [0, 1, 2, 3].map(|i| (a[i] * b[i]).finite())
}

fn scale4(a: IVec4, s: Interval) -> IVec4 {
    a.map(|c| (c * s).finite())
}

fn hull4(a: IVec4, b: IVec4) -> IVec4 {
    [0, 1, 2, 3].map(|i| a[i].hull(b[i]))
}

/// A light's camera-space inputs as the GPU gets them (f64 transform, then f32).
struct GpuLight {
    position: IVec3,
    direction: IVec3,
    cos_half_theta: Interval,
    cos_half_phi: Interval,
}

fn gpu_light(light: &RefLight) -> GpuLight {
    let cast = |v: DVec3| IVec3::around(v, v.abs() * U + DVec3::splat(1e-37));
    GpuLight {
        position: cast(light.position),
        direction: IVec3::around(light.direction, DVec3::splat(8.0 * U)),
        cos_half_theta: Interval::around(light.cos_half_theta, 4.0 * U),
        cos_half_phi: Interval::around(light.cos_half_phi, 4.0 * U),
    }
}

/// `a` if the test is surely true, `b` if surely false, both (and the edge) if it may be
/// either.
fn branch(
    test_lo_true: bool,
    test_hi_true: bool,
    edge: Option<Edge>,
    edges: &mut Vec<Edge>,
    a: impl FnOnce() -> Interval,
    b: impl FnOnce() -> Interval,
) -> Interval {
    match (test_lo_true, test_hi_true) {
        (true, true) => a(),
        (false, false) => b(),
        _ => {
            let (x, y) = (a(), b());
            if let Some(e) = edge {
                if (x.lo - y.lo).abs().max((x.hi - y.hi).abs()) > 1e-6 {
                    edges.push(e);
                }
            }
            x.hull(y)
        }
    }
}

/// Shader `attenuation` over the enclosure of d.
fn attenuation(light: &RefLight, d: Interval, edges: &mut Vec<Edge>) -> Interval {
    if light.kind == LightKind::Directional {
        return Interval::point(1.0);
    }
    // the lit side: 1 / (att0 + att1 d + att2 d^2), FLT_MAX below the floor
    let [a0, a1, a2] = light.att.map(input);
    let denom = a0 + a1 * d + a2 * d * d;
    let mut e = Vec::new();
    let value = branch(
        denom.hi < FLT_MIN_POSITIVE,
        denom.lo < FLT_MIN_POSITIVE,
        Some(Edge::AttenuationFloor),
        &mut e,
        || Interval::point(FLT_MAX),
        || denom.recip().clamp(0.0, FLT_MAX),
    );
    let out = branch(
        d.lo > light.range,
        d.hi > light.range,
        Some(Edge::Range),
        edges,
        || Interval::point(0.0),
        || value,
    );
    if d.lo <= light.range || d.lo.is_nan() {
        edges.append(&mut e);
    }
    out
}

/// Shader `spot_factor` over the enclosure of l.
fn spot_factor(light: &RefLight, g: &GpuLight, l: IVec3, edges: &mut Vec<Edge>) -> Interval {
    if light.kind != LightKind::Spot {
        return Interval::point(1.0);
    }
    let rho = (-g.direction).dot(l);
    let (ct, cp) = (g.cos_half_theta, g.cos_half_phi);
    let between = || {
        let t = ((rho - cp) / (ct - cp)).clamp(0.0, 1.0);
        t.powf_unit(light.falloff).clamp(0.0, 1.0)
    };
    let outer_edge = (light.falloff <= 0.0).then_some(Edge::OuterCone);
    let inner_edge = (light.cos_half_theta <= light.cos_half_phi).then_some(Edge::InnerCone);
    let not_inside = || {
        branch(
            rho.hi <= cp.lo,
            rho.lo <= cp.hi,
            outer_edge,
            &mut Vec::new(),
            || Interval::point(0.0),
            between,
        )
    };
    let mut local = Vec::new();
    let v = branch(
        rho.lo > ct.hi,
        rho.hi > ct.lo,
        inner_edge,
        &mut local,
        || Interval::point(1.0),
        not_inside,
    );
    edges.append(&mut local);
    if outer_edge.is_some() && rho.lo <= cp.hi && rho.hi > cp.lo {
        edges.push(Edge::OuterCone);
    }
    v
}

fn source(s: MaterialSource, states: &RenderStates, v: &RefVertex, m: DVec4) -> IVec4 {
    let c = match s.resolve(states.color_vertex, v.has_color1, v.has_color2) {
        MaterialSource::Color1 => v.color1,
        MaterialSource::Color2 => v.color2,
        MaterialSource::Material => m,
    };
    point4(c)
}

/// The enclosure of `light_vertex(vertex, material, states, lights)` given the f32 path's
/// `error` in the vertex inputs.
pub fn enclose_vertex(
    vertex: &RefVertex,
    error: &VertexError,
    material: &Material,
    states: &RenderStates,
    lights: &[RefLight],
) -> Enclosure {
    let mut edges = Vec::new();
    let sat = |c: IVec4| c.map(|x| x.clamp(0.0, 1.0));
    if !states.lighting {
        return Enclosure {
            color0: sat(point4(vertex.color1)),
            color1: sat(point4(vertex.color2)),
            edges,
        };
    }
    let huge = |v: DVec3| v.abs().max_element() > FLT_MAX * 0.5 || !v.is_finite();
    if error.overflow || huge(vertex.position) || huge(vertex.normal) {
        let any = [Interval::new(0.0, 1.0); 4];
        return Enclosure {
            color0: any,
            color1: any,
            edges: vec![Edge::Overflow],
        };
    }
    let v = IVec3::around(vertex.position, error.position);
    let mut n = IVec3::around(vertex.normal, error.normal);
    if let Some(alt) = error.singular_normal {
        let other = IVec3::around(alt, error.normal);
        n = IVec3([0, 1, 2].map(|i| n.0[i].hull(other.0[i])));
        edges.push(Edge::SingularMatrix);
    }
    if states.normalize_normals {
        n = normalize(n, &mut edges);
    }
    let [cd, cs, ca, ce] = [
        (states.diffuse_source, material.diffuse),
        (states.specular_source, material.specular),
        (states.ambient_source, material.ambient),
        (states.emissive_source, material.emissive),
    ]
    .map(|(s, c)| source(s, states, vertex, c.as_dvec4()));
    let zero = point4(DVec4::ZERO);
    let (mut ambient, mut diffuse, mut specular) = (zero, zero, zero);
    for light in lights {
        let g = gpu_light(light);
        let (l, d) = if light.kind == LightKind::Directional {
            (-g.direction, Interval::point(0.0))
        } else {
            let to_light = g.position - v;
            (normalize(to_light, &mut edges), to_light.length())
        };
        let mut met = Vec::new();
        let scale = (attenuation(light, d, &mut met) * spot_factor(light, &g, l, &mut met))
            .clamp(0.0, FLT_MAX);
        if scale.hi > 1e-36 {
            edges.append(&mut met); // an edge of a light that adds nothing is no edge
        }
        ambient = add4(ambient, scale4(point4(light.ambient), scale));
        let n_dot_l_raw = n.dot(l);
        let n_dot_l = n_dot_l_raw.clamp(0.0, 1.0);
        diffuse = add4(diffuse, scale4(point4(light.diffuse), n_dot_l * scale));
        if states.specular_enable {
            let term = specular_term(light, states, material, v, n, l, scale, &mut edges);
            let with = add4(specular, term);
            specular = match (n_dot_l_raw.lo > 0.0, n_dot_l_raw.hi > 0.0) {
                (true, _) => with,
                (false, false) => specular,
                _ => {
                    if term.iter().any(|c| c.mag() > 1e-6) {
                        edges.push(Edge::NormalDotLight);
                    }
                    hull4(specular, with)
                }
            };
        }
    }
    let global = point4(states.ambient.as_dvec4());
    let mut color0 = add4(ce, mul4(ca, global));
    color0 = add4(color0, mul4(ca, ambient));
    color0 = add4(color0, mul4(cd, diffuse));
    color0[3] = cd[3];
    let color1 = mul4(cs, specular);
    edges.sort();
    edges.dedup();
    Enclosure {
        color0: sat(color0),
        color1: sat(color1),
        edges,
    }
}

fn normalize(v: IVec3, edges: &mut Vec<Edge>) -> IVec3 {
    let n = v.normalize_or_zero();
    if n.0[0] == Interval::new(-1.0, 1.0) {
        edges.push(Edge::ZeroVector);
    }
    n
}

/// One light's specular term `Ls * pow(N.H, P) * scale` (N.L > 0 assumed by the caller).
#[allow(clippy::too_many_arguments)] // the shader's loop state, passed as it is there
fn specular_term(
    light: &RefLight,
    states: &RenderStates,
    material: &Material,
    v: IVec3,
    n: IVec3,
    l: IVec3,
    scale: Interval,
    edges: &mut Vec<Edge>,
) -> IVec4 {
    let h = if states.local_viewer {
        normalize(normalize(-v, edges) + l, edges)
    } else {
        let back = IVec3::around(DVec3::new(0.0, 0.0, -1.0), DVec3::ZERO);
        normalize(l + back, edges)
    };
    let n_dot_h = n.dot(h).clamp(0.0, 1.0);
    let power = material.power as f64;
    let edge = (power == 0.0).then_some(Edge::NormalDotHalf);
    let p = branch(
        n_dot_h.lo > 0.0,
        n_dot_h.hi > 0.0,
        edge,
        edges,
        || n_dot_h.powf_unit(power),
        || Interval::point(0.0),
    );
    scale4(point4(light.specular), p * scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex() -> RefVertex {
        RefVertex {
            position: DVec3::new(0.0, 0.0, 5.0),
            normal: DVec3::new(0.0, 0.0, -1.0),
            color1: DVec4::ONE,
            color2: DVec4::ZERO,
            has_color1: false,
            has_color2: false,
        }
    }

    fn exact() -> VertexError {
        VertexError {
            position: DVec3::ZERO,
            normal: DVec3::ZERO,
            singular_normal: None,
            overflow: false,
        }
    }

    #[test]
    fn a_subnormal_input_may_reach_the_gpu_as_zero() {
        // Found by the scene_render fuzz target: alpha = diffuse.w = 2.97e-43 came out 0.
        let material = Material {
            diffuse: glam::Vec4::new(0.5, 0.5, 0.5, 2.97e-43),
            ..Default::default()
        };
        let e = enclose_vertex(
            &vertex(),
            &exact(),
            &material,
            &RenderStates::default(),
            &[],
        );
        assert!(e.color0[3].contains(0.0) && e.color0[3].contains(2.97e-43_f32 as f64));
        assert!(e.edges.is_empty());
    }

    #[test]
    fn a_subnormal_coordinate_may_count_as_zero() {
        // Found by the scene_render fuzz target: x = 3.57e-43 times a 7.6e12 matrix entry is
        // -2.7e-30 in f64 but 0 on a GPU that flushes the input.
        let world = DMat4::from_cols_array(&[
            -7.6e12, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]);
        let m = GpuMatrices {
            view: DMat4::IDENTITY,
            world,
            frame_view: DMat4::IDENTITY,
            instance: world,
        };
        let p = DVec3::new(3.57e-43_f32 as f64, 0.0, 0.0);
        let e = vertex_error(&m, p, DVec3::Z, DVec3::Z);
        assert!(e.position.x >= 7.6e12 * p.x, "{e:?}");
    }

    #[test]
    fn a_vertex_at_the_range_holds_both_sides_and_says_so() {
        let light = RefLight {
            kind: LightKind::Point,
            diffuse: DVec4::ONE,
            specular: DVec4::ZERO,
            ambient: DVec4::ZERO,
            position: DVec3::new(0.0, 0.0, 2.0),
            direction: DVec3::Z,
            range: 3.0,
            falloff: 1.0,
            att: [1.0, 0.0, 0.0],
            cos_half_theta: 1.0,
            cos_half_phi: 1.0,
        };
        let material = Material {
            diffuse: glam::Vec4::ONE,
            ..Default::default()
        };
        let states = RenderStates::default();
        let e = enclose_vertex(&vertex(), &exact(), &material, &states, &[light]);
        // d = 3 = range exactly: lit (N.L = 1 -> 1) or, within rounding, unlit (0).
        assert_eq!(e.edges, vec![Edge::Range]);
        assert!(e.color0[0].contains(0.0) && e.color0[0].contains(1.0));
        // Well inside the range it is tight: 1 to within a few ULP.
        let near = RefVertex {
            position: DVec3::new(0.0, 0.0, 4.0),
            ..vertex()
        };
        let e = enclose_vertex(&near, &exact(), &material, &states, &[light]);
        assert!(
            e.edges.is_empty() && e.color0[0].lo > 1.0 - 1e-5,
            "{:?}",
            e.color0
        );
    }
}
