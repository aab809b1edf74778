// The fixed-function program: D3D9 lighting, per vertex (D3D9) or per pixel (PER_PIXEL, the
// engine's extension: the same equations on interpolated inputs), then the default texture
// stages (diffuse + specular when SPECULARENABLE, saturated; alpha from the diffuse colour).
// A lit program: its entry points are templates/lit.wgsl's.

fn object_surface(input: VertexInput) -> ObjectSurface {
    return ObjectSurface(input.position, input.normal);
}

fn probe_color1(input: VertexInput, s: ObjectSurface, l: LitVertex) -> vec4<f32> {
    return l.color1;
}
