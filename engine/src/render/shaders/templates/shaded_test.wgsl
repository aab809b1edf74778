// Test-only entry points of a vertex-shader program: the vertex probe (oD0 and oD1 as the
// pixel stage sees them, saturated) and the texture-coordinate probe (oT0 and oT1 exactly
// as written, unclamped: the instruction probe of tests/tests/vs_asm_ops.rs).

@vertex
fn vs_probe(input: VertexInput) -> ProbeOutput {
    let v = shader_vertex(input);
    return ProbeOutput(probe_position(input), saturate(v.diffuse), saturate(v.specular));
}

@vertex
fn vs_probe_texcoords(input: VertexInput) -> ProbeOutput {
    let v = shader_vertex(input);
    return ProbeOutput(probe_position(input), v.tex[0], v.tex[1]);
}
