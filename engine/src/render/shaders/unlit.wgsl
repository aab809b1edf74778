// The unlit program: colour1 if the mesh has it, else the material's diffuse colour.
// An unlit program: its entry points are templates/unlit.wgsl's.

fn unlit_color(input: VertexInput) -> vec4<f32> {
    if ((instances[input.instance].flags & HAS_COLOR1) != 0u) {
        return saturate(input.color1);
    }
    return saturate(material_of(input.instance).diffuse);
}

fn unlit_vertex(input: VertexInput) -> UnlitVertex {
    return UnlitVertex(clip_position(input.instance, input.position), unlit_color(input), vec4<f32>(0.0));
}
