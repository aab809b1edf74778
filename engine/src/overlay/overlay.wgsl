// Overlay text: coloured triangles in target pixels (x right, y down), alpha-blended.

struct Viewport {
    // width, height in pixels, 0, 0
    size: vec4<f32>,
};

@group(0) @binding(0) var<uniform> viewport: Viewport;

struct VertexOutput {
    @builtin(position) position: vec4<f32>,
    @location(0) colour: vec4<f32>,
};

@vertex
fn vs_main(@location(0) pixel: vec2<f32>, @location(1) colour: vec4<f32>) -> VertexOutput {
    let ndc = vec2<f32>(pixel.x / viewport.size.x * 2.0 - 1.0, 1.0 - pixel.y / viewport.size.y * 2.0);
    return VertexOutput(vec4<f32>(ndc, 0.0, 1.0), colour);
}

@fragment
fn fs_main(input: VertexOutput) -> @location(0) vec4<f32> {
    return input.colour;
}
