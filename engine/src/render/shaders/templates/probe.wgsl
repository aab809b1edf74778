// The vertex probe's fragment stage, shared by every templated program: one texel per
// vertex, both outputs exactly as the vertex stage wrote them.

@fragment
fn fs_probe(input: ProbeOutput) -> ProbeTargets {
    return ProbeTargets(input.color0, input.color1);
}
