// The entry points of a vertex-shader program (ProgramKind::VertexShader), appended to its
// body. The body defines `shader_vertex(input)`: D3D9's vertex shader outputs; the
// fixed-function pixel stage follows them as in D3D9 (texture stages, specular add, fog,
// alpha test). Mirrored in f64 by tests/src/raster_asm.rs over reference/vs_interp.rs.

struct ShaderVertex {
    // oPos
    clip: vec4<f32>,
    // oD0 and oD1 as written (saturated here, before interpolation)
    diffuse: vec4<f32>,
    specular: vec4<f32>,
    // oT0..oT7 as written (texture coordinates are not clamped)
    tex: array<vec4<f32>, 8>,
    // oFog: the fog factor (saturated here)
    fog: f32,
    // oPts (point lists only; triangles ignore it)
    point_size: f32,
};

// (no oD1 varying when the shader never writes oD1: its black adds nothing)
struct ShadedOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) @COLOR_INTERP color0: vec4<f32>,
@SHADED_COLOR1_FIELD
@TEXCOORD_FIELDS_AT_2
@FOG_FIELD_LIT
};

@vertex
fn vs_main(input: VertexInput) -> ShadedOutput {
    let v = shader_vertex(input);
    var out = ShadedOutput(d3d9_pixel_center(v.clip), saturate(v.diffuse) @SHADED_COLOR1_ARG @SHADED_TEXCOORD_ARGS @SHADED_FOG_ARG);
#if POINTS
    // oPts (the shader's, else D3DRS_POINTSIZE), clamped
    out.position = d3d9_point_clip(out.position, input, d3d9_point_size(v.point_size));
@POINT_SPRITE_COORDS
#endif
    return out;
}

@fragment
fn fs_main(input: ShadedOutput) -> D3d9Output {
    return d3d9_output(d3d9_apply_fog(@SHADED_CHAIN, @FOG_FACTOR), input.position);
}
