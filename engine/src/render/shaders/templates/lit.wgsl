// The entry points of a lit program (ProgramKind::Lit), appended to its body. The body
// defines `object_surface(input)`: the object-space position and normal D3D9's lighting
// lights (the mesh's own for the fixed-function program, a displaced surface for water).
// POINTS: each vertex spreads to its corner of the point's square (points.wgsl).

struct ObjectSurface {
    position: vec3<f32>,
    normal: vec3<f32>,
};

#if PER_PIXEL
@vertex
fn vs_main(input: VertexInput) -> PixelVertex {
    let s = object_surface(input);
    var out = pixel_vertex(input, s.position, s.normal);
#if POINTS
    out.position = d3d9_point_clip(out.position, input, d3d9_fixed_point_size(input, s.position));
@POINT_SPRITE_COORDS
#endif
    return out;
}

@fragment
fn fs_main(input: PixelVertex) -> D3d9Output {
    let l = lit_pixel(input);
    return d3d9_output(d3d9_apply_fog(@PIXEL_CHAIN, @FOG_FACTOR), input.position);
}
#else
@vertex
fn vs_main(input: VertexInput) -> LitOutput {
    let s = object_surface(input);
    var out = lit_output(input, s.position, s.normal);
#if POINTS
    out.position = d3d9_point_clip(out.position, input, d3d9_fixed_point_size(input, s.position));
@POINT_SPRITE_COORDS
#endif
    return out;
}

@fragment
fn fs_main(input: LitOutput) -> D3d9Output {
    return d3d9_output(d3d9_apply_fog(@LIT_CHAIN, @FOG_FACTOR), input.position);
}
#endif
