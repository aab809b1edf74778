// The entry points of a lit program (ProgramKind::Lit), appended to its body. The body
// defines `object_surface(input)`: the object-space position and normal D3D9's lighting
// lights (the mesh's own for the fixed-function program, a displaced surface for water).

struct ObjectSurface {
    position: vec3<f32>,
    normal: vec3<f32>,
};

#if PER_PIXEL
@vertex
fn vs_main(input: VertexInput) -> PixelVertex {
    let s = object_surface(input);
    return pixel_vertex(input, s.position, s.normal);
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
    return lit_output(input, s.position, s.normal);
}

@fragment
fn fs_main(input: LitOutput) -> D3d9Output {
    return d3d9_output(d3d9_apply_fog(@LIT_CHAIN, @FOG_FACTOR), input.position);
}
#endif
