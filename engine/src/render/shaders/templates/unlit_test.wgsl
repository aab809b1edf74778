// Test-only entry point of an unlit program: the vertex probe.

@vertex
fn vs_probe(input: VertexInput) -> ProbeOutput {
    let v = unlit_vertex(input);
    return ProbeOutput(probe_position(input), saturate(v.color), v.probe);
}
