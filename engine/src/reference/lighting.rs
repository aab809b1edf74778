//! D3D9 fixed-function vertex lighting in f64: the independent CPU reference.
//!
//! Mirrors `render/shaders/lighting.wgsl` function for function and line for line, but in f64 and
//! from the components themselves (matrices, light transforms and cosines are recomputed
//! here in f64), so the GPU path is checked against the equations, not against itself.

use glam::{DMat3, DMat4, DVec3, DVec4};

use crate::light::{Light, LightKind};
use crate::material::{Material, MaterialSource};
use crate::render_states::RenderStates;

/// f32's largest finite value, the clamp of every partial sum (as the shader).
pub const FLT_MAX: f64 = f32::MAX as f64;
/// f32's smallest positive normal value; attenuation denominators below it give FLT_MAX.
pub const FLT_MIN_POSITIVE: f64 = f32::MIN_POSITIVE as f64;

/// A light in camera space, f64.
#[derive(Clone, Copy, Debug)]
pub struct RefLight {
    /// Light type.
    pub kind: LightKind,
    /// Diffuse colour.
    pub diffuse: DVec4,
    /// Specular colour.
    pub specular: DVec4,
    /// Ambient colour.
    pub ambient: DVec4,
    /// Camera-space position.
    pub position: DVec3,
    /// Camera-space unit direction.
    pub direction: DVec3,
    /// Range.
    pub range: f64,
    /// Falloff.
    pub falloff: f64,
    /// att0, att1, att2.
    pub att: [f64; 3],
    /// cos(theta / 2).
    pub cos_half_theta: f64,
    /// cos(phi / 2).
    pub cos_half_phi: f64,
}

fn d4(v: glam::Vec4) -> DVec4 {
    v.as_dvec4()
}

/// `view_from_world` in f64 applied to a world-space light.
pub fn light_to_view(light: &Light, view_from_world: &DMat4) -> RefLight {
    let position = *view_from_world * light.position.as_dvec3().extend(1.0);
    RefLight {
        kind: light.kind,
        diffuse: d4(light.diffuse),
        specular: d4(light.specular),
        ambient: d4(light.ambient),
        position: position.truncate(),
        direction: normalize_or_zero(view_from_world.transform_vector3(light.direction.as_dvec3())),
        range: light.range as f64,
        falloff: light.falloff as f64,
        att: [
            light.attenuation0 as f64,
            light.attenuation1 as f64,
            light.attenuation2 as f64,
        ],
        cos_half_theta: (light.theta as f64 * 0.5).cos(),
        cos_half_phi: (light.phi as f64 * 0.5).cos(),
    }
}

/// Normal matrix in f64: upper 3x3 of the inverse transpose of the 4x4 matrix, or the
/// matrix itself when singular.
pub fn normal_matrix(view_from_object: &DMat4) -> DMat3 {
    let det = view_from_object.determinant();
    if det != 0.0 && det.is_finite() {
        let inv_t = view_from_object.inverse().transpose();
        if inv_t.is_finite() {
            return DMat3::from_mat4(inv_t);
        }
    }
    DMat3::from_mat4(*view_from_object)
}

/// Clamp to the finite f32 range (shader: `finite4`).
pub fn finite4(x: DVec4) -> DVec4 {
    x.clamp(DVec4::splat(-FLT_MAX), DVec4::splat(FLT_MAX))
}

/// Zero stays zero (shader: `normalize_or_zero`).
pub fn normalize_or_zero(v: DVec3) -> DVec3 {
    let len2 = v.dot(v);
    if len2 > 0.0 {
        return v / len2.sqrt();
    }
    DVec3::ZERO
}

/// Shader: `pixel_normal`: the interpolated normal renormalised to the interpolated length
/// of the vertex normals (clamped to f32's range as the shader).
pub fn pixel_normal(n: DVec3, length: f64) -> DVec3 {
    normalize_or_zero(n) * length.min(FLT_MAX)
}

/// Shader: `attenuation`.
pub fn attenuation(light: &RefLight, d: f64) -> f64 {
    if light.kind == LightKind::Directional {
        return 1.0;
    }
    if d > light.range {
        return 0.0;
    }
    let denom = light.att[0] + light.att[1] * d + light.att[2] * d * d;
    if denom < FLT_MIN_POSITIVE {
        return FLT_MAX;
    }
    1.0 / denom
}

/// Shader: `spot_factor`.
pub fn spot_factor(light: &RefLight, l: DVec3) -> f64 {
    if light.kind != LightKind::Spot {
        return 1.0;
    }
    let rho = (-light.direction).dot(l);
    if rho > light.cos_half_theta {
        return 1.0;
    }
    if rho <= light.cos_half_phi {
        return 0.0;
    }
    let t = (rho - light.cos_half_phi) / (light.cos_half_theta - light.cos_half_phi);
    t.powf(light.falloff).clamp(0.0, 1.0)
}

/// Shader: `pick_source`.
pub fn pick_source(source: MaterialSource, material: DVec4, c1: DVec4, c2: DVec4) -> DVec4 {
    match source {
        MaterialSource::Color1 => c1,
        MaterialSource::Color2 => c2,
        MaterialSource::Material => material,
    }
}

/// One vertex's lighting inputs (camera space, colours already defaulted when absent).
#[derive(Clone, Copy, Debug)]
pub struct RefVertex {
    /// Camera-space position.
    pub position: DVec3,
    /// Camera-space normal (transformed, not renormalised).
    pub normal: DVec3,
    /// Vertex colour1 (white when absent).
    pub color1: DVec4,
    /// Vertex colour2 (black when absent).
    pub color2: DVec4,
    /// Whether the mesh has colour1.
    pub has_color1: bool,
    /// Whether the mesh has colour2.
    pub has_color2: bool,
}

/// Shader: `d3d9_light_vertex`. Returns the saturated (colour0, colour1).
pub fn light_vertex(
    vertex: &RefVertex,
    material: &Material,
    states: &RenderStates,
    lights: &[RefLight],
) -> (DVec4, DVec4) {
    let (v, c1, c2) = (vertex.position, vertex.color1, vertex.color2);
    if !states.lighting {
        return (saturate(c1), saturate(c2));
    }
    let mut n = vertex.normal;
    if states.normalize_normals {
        n = normalize_or_zero(n);
    }
    let src =
        |s: MaterialSource| s.resolve(states.color_vertex, vertex.has_color1, vertex.has_color2);
    let cd = pick_source(src(states.diffuse_source), d4(material.diffuse), c1, c2);
    let cs = pick_source(src(states.specular_source), d4(material.specular), c1, c2);
    let ca = pick_source(src(states.ambient_source), d4(material.ambient), c1, c2);
    let ce = pick_source(src(states.emissive_source), d4(material.emissive), c1, c2);
    let power = material.power as f64;

    let mut ambient = DVec4::ZERO;
    let mut diffuse = DVec4::ZERO;
    let mut specular = DVec4::ZERO;
    for light in lights {
        let mut l = -light.direction;
        let mut d = 0.0;
        if light.kind != LightKind::Directional {
            let to_light = light.position - v;
            d = to_light.length();
            l = normalize_or_zero(to_light);
        }
        let mut scale = attenuation(light, d);
        scale *= spot_factor(light, l);
        ambient = finite4(ambient + finite4(light.ambient * scale));
        let n_dot_l = n.dot(l).clamp(0.0, 1.0);
        diffuse = finite4(diffuse + finite4(light.diffuse * (n_dot_l * scale)));
        if states.specular_enable && n_dot_l > 0.0 {
            let h = if states.local_viewer {
                normalize_or_zero(normalize_or_zero(-v) + l)
            } else {
                normalize_or_zero(l + DVec3::new(0.0, 0.0, -1.0))
            };
            let n_dot_h = n.dot(h).clamp(0.0, 1.0);
            if n_dot_h > 0.0 {
                specular =
                    finite4(specular + finite4(light.specular * (n_dot_h.powf(power) * scale)));
            }
        }
    }
    let mut color0 = finite4(ce + finite4(ca * d4(states.ambient)));
    color0 = finite4(color0 + finite4(ca * ambient));
    color0 = finite4(color0 + finite4(cd * diffuse));
    color0.w = cd.w;
    let color1 = finite4(cs * specular);
    (saturate(color0), saturate(color1))
}

/// Clamp each channel to [0, 1].
pub fn saturate(x: DVec4) -> DVec4 {
    x.clamp(DVec4::ZERO, DVec4::ONE)
}

#[cfg(test)]
mod tests {
    //! Hand-derived values for each equation.
    use super::*;

    fn point(att: [f64; 3], range: f64) -> RefLight {
        RefLight {
            kind: LightKind::Point,
            diffuse: DVec4::ONE,
            specular: DVec4::ONE,
            ambient: DVec4::ZERO,
            position: DVec3::ZERO,
            direction: DVec3::Z,
            range,
            falloff: 0.0,
            att,
            cos_half_theta: 1.0,
            cos_half_phi: 1.0,
        }
    }

    #[test]
    fn attenuation_is_constant_linear_quadratic() {
        // 1 / (1 + 0.5 * 2 + 0.25 * 4) = 1/3
        assert!((attenuation(&point([1.0, 0.5, 0.25], 10.0), 2.0) - 1.0 / 3.0).abs() < 1e-15);
        assert_eq!(attenuation(&point([1.0, 0.0, 0.0], 2.0), 2.0), 1.0); // d == range is lit
        assert_eq!(attenuation(&point([1.0, 0.0, 0.0], 2.0), 2.0 + 1e-9), 0.0);
        assert_eq!(attenuation(&point([0.0, 0.0, 0.0], 2.0), 1.0), FLT_MAX); // 1/0 clamps
        let mut d = point([0.0; 3], 0.0);
        d.kind = LightKind::Directional;
        assert_eq!(attenuation(&d, 1e30), 1.0);
    }

    #[test]
    fn spot_factor_between_the_cones() {
        let mut s = point([1.0, 0.0, 0.0], 10.0);
        s.kind = LightKind::Spot;
        s.cos_half_theta = 0.9;
        s.cos_half_phi = 0.5;
        s.falloff = 2.0;
        // rho = 0.7 -> ((0.7 - 0.5) / (0.9 - 0.5))^2 = 0.25; l points back along -direction.
        let l = DVec3::new((1.0f64 - 0.49).sqrt(), 0.0, -0.7);
        assert!((spot_factor(&s, l) - 0.25).abs() < 1e-12);
        assert_eq!(spot_factor(&s, DVec3::new(0.0, 0.0, -1.0)), 1.0);
        assert_eq!(spot_factor(&s, DVec3::new(1.0, 0.0, 0.0)), 0.0);
        s.falloff = -1.0;
        assert_eq!(spot_factor(&s, l), 1.0); // 2^1 clamped
    }

    #[test]
    fn wine_local_viewer_specular_value() {
        // Vertex (-0.5, 0.5, 1), N = (0,0,-1), directional light along +z, P = 30:
        // norm(-V) = (0.408248, -0.408248, -0.816497); + L = (.., -1.816497), length 1.906041;
        // N.H = 0.953022, ^30 = 0.236085 -> 60.20 / 255, Wine's 0x3c after rounding.
        let light = RefLight {
            kind: LightKind::Directional,
            ..point([0.0; 3], 0.0)
        };
        let vertex = RefVertex {
            position: DVec3::new(-0.5, 0.5, 1.0),
            normal: DVec3::new(0.0, 0.0, -1.0),
            color1: DVec4::ONE,
            color2: DVec4::ZERO,
            has_color1: false,
            has_color2: false,
        };
        let material = Material {
            specular: glam::Vec4::ONE,
            power: 30.0,
            ..Default::default()
        };
        let states = RenderStates {
            specular_enable: true,
            ..Default::default()
        };
        let (_, spec) = light_vertex(&vertex, &material, &states, &[light]);
        assert!((spec.x * 255.0 - 60.20).abs() < 0.01, "{}", spec.x * 255.0);
        let non_local = RenderStates {
            local_viewer: false,
            ..states
        };
        let (_, spec) = light_vertex(&vertex, &material, &non_local, &[light]);
        assert_eq!(spec.x, 1.0); // H = norm(L + (0,0,-1)) = N
    }

    #[test]
    fn normal_matrix_of_scale_and_singular() {
        let m = normal_matrix(&DMat4::from_scale(DVec3::splat(2.0)));
        assert!((m * DVec3::Z - DVec3::Z * 0.5).length() < 1e-15);
        let singular = DMat4::from_cols_array(&[
            1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.5, 1.0,
        ]);
        assert_eq!(normal_matrix(&singular), DMat3::from_mat4(singular));
    }
}
