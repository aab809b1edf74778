// D3D9 fixed-function vertex lighting in camera space.
// Mirrored line for line by reference/lighting.rs (f64); keep both in step.
//
// Specialisation (see shaders/variant.rs): `#if` features drop code a pipeline's draws cannot
// reach. LIT: lighting on; SPECULAR: SPECULARENABLE; ATTENUATION: some point or spot
// light; SPOT: some spot light; DYNAMIC: vertex colours and material sources read from the
// instance at run time (else COLOR1 / COLOR2 and the @SOURCES constant are fixed per
// pipeline). With every feature on, this is the unspecialised shader.

// Clamp to the finite f32 range so sums never reach inf and inf * 0 never makes NaN.
fn finite4(x: vec4<f32>) -> vec4<f32> {
    return clamp(x, vec4<f32>(-FLT_MAX), vec4<f32>(FLT_MAX));
}

// The largest magnitude of the components.
fn max_abs3(v: vec3<f32>) -> f32 {
    return max(max(abs(v.x), abs(v.y)), abs(v.z));
}

// dot(v, v) is exact enough to normalise by when it is neither tiny nor huge: below 1e-30 a
// component's square may underflow, above 1e38 the sum may overflow. Then (rarely) the
// vector is first scaled by its largest component, so any finite f32 vector works.
fn plain_length2(len2: f32) -> bool {
    return len2 > 1e-30 && len2 < 1e38;
}

// A zero vector stays zero instead of becoming NaN; any other finite vector normalises.
fn normalize_or_zero(v: vec3<f32>) -> vec3<f32> {
    let len2 = dot(v, v);
    if (plain_length2(len2)) {
        return v * inverseSqrt(len2);
    }
    let m = max_abs3(v);
    if (m > 0.0) {
        let u = v * (1.0 / m);
        return u * inverseSqrt(dot(u, u));
    }
    return vec3<f32>(0.0);
}

// length(v), finite for every finite v (up to FLT_MAX), scaled as normalize_or_zero.
fn length_scaled(v: vec3<f32>) -> f32 {
    let len2 = dot(v, v);
    if (plain_length2(len2)) {
        return sqrt(len2);
    }
    let m = max_abs3(v);
    if (m > 0.0) {
        return min(m * length(v * (1.0 / m)), FLT_MAX);
    }
    return 0.0;
}

// normalize_or_zero(v) (xyz) and length_scaled(v) (w) from one dot product.
fn direction_and_length(v: vec3<f32>) -> vec4<f32> {
    let len2 = dot(v, v);
    if (plain_length2(len2)) {
        let len = sqrt(len2);
        return vec4<f32>(v * (1.0 / len), len);
    }
    let m = max_abs3(v);
    if (m > 0.0) {
        let u = v * (1.0 / m);
        let len = length(u);
        return vec4<f32>(u * (1.0 / len), min(m * len, FLT_MAX));
    }
    return vec4<f32>(0.0);
}

// Atten = 1 / (att0 + att1 d + att2 d^2); 1 for directional; 0 beyond range;
// 1/0 clamps to FLT_MAX (DXVK).
fn attenuation(light: Light, d: f32) -> f32 {
    if (light.kind == LIGHT_DIRECTIONAL) {
        return 1.0;
    }
    if (d > light.range) {
        return 0.0;
    }
    let denom = light.att0 + light.att1 * d + light.att2 * d * d;
    if (denom < FLT_MIN_POSITIVE) {
        return FLT_MAX;
    }
    return 1.0 / denom;
}

// Spot factor as the seed: rho = norm(-dir) . norm(vertex -> light), compared with the
// cosines of the half angles; the falloff power is clamped to [0, 1] (DXVK).
fn spot_factor(light: Light, l: vec3<f32>) -> f32 {
    if (light.kind != LIGHT_SPOT) {
        return 1.0;
    }
    let rho = dot(-light.direction.xyz, l);
    if (rho > light.cos_half_theta) {
        return 1.0;
    }
    if (rho <= light.cos_half_phi) {
        return 0.0;
    }
    let t = (rho - light.cos_half_phi) / (light.cos_half_theta - light.cos_half_phi);
    return clamp(pow(t, light.falloff), 0.0, 1.0);
}

fn pick_source(source: u32, material: vec4<f32>, c1: vec4<f32>, c2: vec4<f32>) -> vec4<f32> {
    if (source == 1u) {
        return c1;
    }
    if (source == 2u) {
        return c2;
    }
    return material;
}

struct LitVertex {
    color0: vec4<f32>,
    color1: vec4<f32>,
};

// The three light sums of a vertex or pixel, before the material colours multiply them.
struct LightSums {
    ambient: vec4<f32>,
    diffuse: vec4<f32>,
    specular: vec4<f32>,
};

// Which lights d3d9_light_sums adds: all (no shadows, or per-pixel mode), those without a
// shadow map (the vertex stage of per-vertex mode with shadows) or those with one (its
// pixel stage; shadow.rs's module doc).
const LIGHTS_ALL: u32 = 0u;
const LIGHTS_UNSHADOWED: u32 = 1u;
const LIGHTS_SHADOWED: u32 = 2u;

// The ambient, diffuse and specular sums over `inst`'s lights `select`s (SHADOWS: a light
// with a shadow map has its diffuse and specular terms times its shadow factor; its ambient
// term is not shadowed). `v` camera-space position, `n` the normal as lit.
fn d3d9_light_sums(inst: Instance, power: f32, v: vec3<f32>, n: vec3<f32>, select: u32) -> LightSums {
    let specular_enabled = (frame.flags & STATE_SPECULAR_ENABLE) != 0u;
    let local_viewer = (frame.flags & STATE_LOCAL_VIEWER) != 0u;
    var ambient = vec4<f32>(0.0);
    var diffuse = vec4<f32>(0.0);
    var specular = vec4<f32>(0.0);
    for (var k = 0u; k < inst.light_count; k = k + 1u) {
        let light = lights[light_indices[inst.light_offset + k]];
#if SHADOWS
        if ((select == LIGHTS_UNSHADOWED && light.shadow != 0u) || (select == LIGHTS_SHADOWED && light.shadow == 0u)) {
            continue;
        }
#endif
        var l = -light.direction.xyz;
        var d = 0.0;
#if ATTENUATION
        if (light.kind != LIGHT_DIRECTIONAL) {
            let to_light = light.position.xyz - v;
            let dl = direction_and_length(to_light);
            d = dl.w;
            l = dl.xyz;
        }
        var scale = attenuation(light, d);
#else
        var scale = 1.0;
#endif
#if SPOT
        scale = scale * spot_factor(light, l);
#endif
        ambient = finite4(ambient + finite4(light.ambient * scale));
#if SHADOWS
        // the shadow factor scales the diffuse and specular terms only
        if (light.shadow != 0u && scale > 0.0) {
            scale = scale * shadow_factor(light.shadow - 1u, v, n);
        }
#endif
        let n_dot_l = clamp(dot(n, l), 0.0, 1.0);
        diffuse = finite4(diffuse + finite4(light.diffuse * (n_dot_l * scale)));
#if SPECULAR
        if (specular_enabled && n_dot_l > 0.0) {
            var h = vec3<f32>(0.0);
            if (local_viewer) {
                h = normalize_or_zero(normalize_or_zero(-v) + l);
            } else {
                h = normalize_or_zero(l + vec3<f32>(0.0, 0.0, -1.0));
            }
            let n_dot_h = clamp(dot(n, h), 0.0, 1.0);
            if (n_dot_h > 0.0) {
                specular = finite4(specular + finite4(light.specular * (pow(n_dot_h, power) * scale)));
            }
        }
#endif
    }
    return LightSums(ambient, diffuse, specular);
}

// The normal D3D9 lights with: as transformed, renormalised with NORMALIZENORMALS.
fn lit_normal(n: vec3<f32>) -> vec3<f32> {
    if ((frame.flags & STATE_NORMALIZE_NORMALS) != 0u) {
        return normalize_or_zero(n);
    }
    return n;
}

// Lights one vertex of `instance`. `v` camera-space position, `n` camera-space normal (as
// transformed, not renormalised unless NORMALIZENORMALS), `c1`/`c2` the vertex colours
// (already defaulted when absent).
fn d3d9_light_vertex(instance: u32, v: vec3<f32>, n_in: vec3<f32>, c1: vec4<f32>, c2: vec4<f32>) -> LitVertex {
    return d3d9_light_with(instance, v, n_in, c1, c2, LightSums(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0)), LIGHTS_ALL);
}

// d3d9_light_vertex over the lights `select`s, `before` (the interpolated per-vertex sums
// of the other lights, VERTEX_SUMS) added to their sums; composed and saturated here.
fn d3d9_light_with(instance: u32, v: vec3<f32>, n_in: vec3<f32>, c1: vec4<f32>, c2: vec4<f32>, before: LightSums, select: u32) -> LitVertex {
#if !LIT
    return LitVertex(saturate(c1), saturate(c2));
#else
    if ((frame.flags & STATE_LIGHTING) == 0u) {
        return LitVertex(saturate(c1), saturate(c2));
    }
    let inst = instances[instance];
    let mat = materials[inst.material];
    let n = lit_normal(n_in);
    let sources = @SOURCES;
    let cd = pick_source(sources & 3u, mat.diffuse, c1, c2);
    let cs = pick_source((sources >> 2u) & 3u, mat.specular, c1, c2);
    let ca = pick_source((sources >> 4u) & 3u, mat.ambient, c1, c2);
    let ce = pick_source((sources >> 6u) & 3u, mat.emissive, c1, c2);
    var sums = d3d9_light_sums(inst, mat.power, v, n, select);
#if VERTEX_SUMS
    sums = LightSums(
        finite4(before.ambient + sums.ambient),
        finite4(before.diffuse + sums.diffuse),
        finite4(before.specular + sums.specular),
    );
#endif
    var color0 = finite4(ce + finite4(ca * frame.global_ambient));
    color0 = finite4(color0 + finite4(ca * sums.ambient));
    color0 = finite4(color0 + finite4(cd * sums.diffuse));
    color0.w = cd.w;
    let color1 = finite4(cs * sums.specular);
    return LitVertex(saturate(color0), saturate(color1));
#endif
}

// The unsaturated sums of the lights without a shadow map at a vertex (VERTEX_SUMS: per-
// vertex mode with shadows; zero with lighting off).
fn d3d9_vertex_sums(instance: u32, v: vec3<f32>, n_in: vec3<f32>) -> LightSums {
    let zero = LightSums(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
#if !LIT
    return zero;
#else
    if ((frame.flags & STATE_LIGHTING) == 0u) {
        return zero;
    }
    let inst = instances[instance];
    return d3d9_light_sums(inst, materials[inst.material].power, v, lit_normal(n_in), LIGHTS_UNSHADOWED);
#endif
}

// Per-pixel lighting's normal: the interpolated normal renormalised to the interpolated
// length of the vertex normals (unit stays unit; scaled normals keep D3D9's scaling).
fn pixel_normal(n: vec4<f32>) -> vec3<f32> {
    return normalize_or_zero(n.xyz) * min(n.w, FLT_MAX);
}

// Camera-space position of a vertex (D3D9: divided by w as Wine does).
fn view_position(instance: u32, position: vec3<f32>) -> vec3<f32> {
    let world = instances[instance].world_from_object * vec4<f32>(position, 1.0);
    let p = frame.view_from_world * world;
    if (p.w != 0.0) {
        return p.xyz / p.w;
    }
    return p.xyz;
}

// Camera-space normal: the world normal matrix, then the view's.
fn view_normal(instance: u32, normal: vec3<f32>) -> vec3<f32> {
    let world = instances[instance].normal_from_object * vec4<f32>(normal, 0.0);
    return (frame.normal_view_from_world * world).xyz;
}

// The vertex colours with D3D9's defaults for absent streams: colour1 white, colour2 black.
fn vertex_color1(input: VertexInput) -> vec4<f32> {
#if DYNAMIC
    if ((instances[input.instance].flags & HAS_COLOR1) != 0u) {
        return input.color1;
    }
    return vec4<f32>(1.0);
#else
#if COLOR1
    return input.color1;
#else
    return vec4<f32>(1.0);
#endif
#endif
}

fn vertex_color2(input: VertexInput) -> vec4<f32> {
#if DYNAMIC
    if ((instances[input.instance].flags & HAS_COLOR2) != 0u) {
        return input.color2;
    }
    return vec4<f32>(0.0);
#else
#if COLOR2
    return input.color2;
#else
    return vec4<f32>(0.0);
#endif
#endif
}

// D3D9 lighting of an object-space vertex `position` / `normal` of `input`'s instance (the
// programs pass the mesh's, or a displaced surface's).
// Pre-transformed vertices are not lit: their colours pass through.
fn light_object_vertex(input: VertexInput, position: vec3<f32>, normal: vec3<f32>) -> LitVertex {
#if PRETRANSFORMED
    return LitVertex(saturate(vertex_color1(input)), saturate(vertex_color2(input)));
#else
    return d3d9_light_vertex(
        input.instance,
        view_position(input.instance, position),
        view_normal(input.instance, normal),
        vertex_color1(input),
        vertex_color2(input),
    );
#endif
}

#if !PER_PIXEL
// Per-vertex (D3D9) lighting's vertex outputs: the two lit colours, interpolated.
struct LitOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) @COLOR_INTERP color0: vec4<f32>,
    @location(1) @COLOR_INTERP color1: vec4<f32>,
@TEXCOORD_FIELDS_AT_2
@FOG_FIELD_LIT
};

// The per-vertex outputs of an object-space vertex `position` / `normal` of `input`'s instance.
fn lit_output(input: VertexInput, position: vec3<f32>, normal: vec3<f32>) -> LitOutput {
#if PRETRANSFORMED
    // D3DFVF_XYZRHW: screen position and rhw (in normal.x); no transform, no lighting; the
    // fog and the generated coordinates see the screen position as `eye`
    let eye = position;
    let n = vec3<f32>(0.0);
    let l = LitVertex(saturate(vertex_color1(input)), saturate(vertex_color2(input)));
    let clip = d3d9_pixel_center(pretransformed_clip(position, normal.x));
#else
    // camera-space position and normal: lit here, and the texture stages' generated
    // coordinates start from them (the texcoord arguments after the colours)
    let eye = view_position(input.instance, position);
    let n = view_normal(input.instance, normal);
    let l = d3d9_light_vertex(input.instance, eye, n, vertex_color1(input), vertex_color2(input));
    let clip = d3d9_pixel_center(clip_position(input.instance, position));
#endif
    return LitOutput(clip, l.color0, l.color1 @LIT_TEXCOORD_ARGS @LIT_FOG_ARG);
}
#endif

#if PER_PIXEL
// Per-pixel lighting's vertex outputs: what the fragment stage lights.
struct PixelVertex {
    @builtin(position) position: vec4<f32>,
    // camera-space position
    @location(0) @COLOR_INTERP view_position: vec3<f32>,
    // camera-space normal as transformed (xyz) and its length (w)
    @location(1) @COLOR_INTERP view_normal: vec4<f32>,
    // vertex colours, defaulted when absent
    @location(2) @COLOR_INTERP color1: vec4<f32>,
    @location(3) @COLOR_INTERP color2: vec4<f32>,
    @location(4) @interpolate(flat) instance: u32,
@TEXCOORD_FIELDS_AT_5
@FOG_FIELD_PIXEL
#if VERTEX_SUMS
    // per-vertex mode with shadows: the unshadowed lights' sums, interpolated
    @SUMS_LOCATION_0 @COLOR_INTERP sum_ambient: vec4<f32>,
    @SUMS_LOCATION_1 @COLOR_INTERP sum_diffuse: vec4<f32>,
    @SUMS_LOCATION_2 @COLOR_INTERP sum_specular: vec4<f32>,
#endif
};

// The per-pixel outputs of an object-space vertex `position` / `normal` of `input`'s instance.
fn pixel_vertex(input: VertexInput, position: vec3<f32>, normal: vec3<f32>) -> PixelVertex {
#if PRETRANSFORMED
    // D3DFVF_XYZRHW, as lit_output: the colours saturated per vertex, as D3D9's
    let eye = position;
    let n = vec3<f32>(0.0);
    let clip = d3d9_pixel_center(pretransformed_clip(position, normal.x));
    let c1 = saturate(vertex_color1(input));
    let c2 = saturate(vertex_color2(input));
#else
    let eye = view_position(input.instance, position);
    let n = view_normal(input.instance, normal);
    let clip = d3d9_pixel_center(clip_position(input.instance, position));
    let c1 = vertex_color1(input);
    let c2 = vertex_color2(input);
#endif
#if VERTEX_SUMS
#if PRETRANSFORMED
    let sums = LightSums(vec4<f32>(0.0), vec4<f32>(0.0), vec4<f32>(0.0));
#else
    let sums = d3d9_vertex_sums(input.instance, eye, n);
#endif
#endif
    return PixelVertex(
        clip,
        eye,
        vec4<f32>(n, length_scaled(n)),
        c1,
        c2,
        input.instance @PIXEL_TEXCOORD_ARGS @PIXEL_FOG_ARG
#if VERTEX_SUMS
        , sums.ambient, sums.diffuse, sums.specular
#endif
    );
}

// D3D9 lighting of one fragment from the interpolated inputs (none for pre-transformed
// vertices: their colours pass through).
fn lit_pixel(v: PixelVertex) -> LitVertex {
#if PRETRANSFORMED
    return LitVertex(v.color1, v.color2);
#else
#if VERTEX_SUMS
    let before = LightSums(v.sum_ambient, v.sum_diffuse, v.sum_specular);
    return d3d9_light_with(v.instance, v.view_position, pixel_normal(v.view_normal), v.color1, v.color2, before, LIGHTS_SHADOWED);
#else
    return d3d9_light_vertex(v.instance, v.view_position, pixel_normal(v.view_normal), v.color1, v.color2);
#endif
#endif
}
#endif
