// D3D9 point lists (points.rs, mirrored by tests/src/raster_points.rs): a point-list mesh
// holds four copies of each point (corners top-left, top-right, bottom-left, bottom-right)
// that the POINTS variant's vertex stage spreads into the point's square, `size` pixels a
// side. Frame.point = (POINTSIZE, POINTSIZE_MIN, POINTSIZE_MAX, POINTSPRITEENABLE),
// Frame.point_scale = (POINTSCALE_A, _B, _C, POINTSCALEENABLE).

// MAX_POINT_SIZE (points.rs) is appended by compose.rs.

// This vertex's corner of its point's square: x, y in {-1, 1}, y up.
fn d3d9_point_corner(input: VertexInput) -> vec2<f32> {
    let k = (input.index - instances[input.instance].base_vertex) % 4u;
    return vec2<f32>(select(-1.0, 1.0, (k & 1u) != 0u), select(1.0, -1.0, k >= 2u));
}

// The drawn size: clamped to [POINTSIZE_MIN, min(POINTSIZE_MAX, MAX_POINT_SIZE)]; 0 for NaN.
fn d3d9_point_size(size: f32) -> f32 {
    let hi = min(frame.point.z, MAX_POINT_SIZE);
    let lo = min(frame.point.y, hi);
    // NaN, by its bits (a comparison may be assumed NaN-free)
    if ((bitcast<u32>(size) & 0x7fffffffu) > 0x7f800000u) {
        return 0.0;
    }
    return clamp(size, lo, hi);
}

// POINTSIZE, scaled with POINTSCALEENABLE at eye distance `de`: H sqrt(1 / (A + B De + C De^2)).
fn d3d9_point_scaled(de: f32) -> f32 {
    let size = frame.point.x;
    if (frame.point_scale.w == 0.0) {
        return size;
    }
    let s = frame.point_scale;
    let q = s.x + s.y * de + s.z * de * de;
    if (q <= 0.0) {
        return MAX_POINT_SIZE;
    }
    return size * frame.viewport.y * sqrt(1.0 / q);
}

// The fixed-function size of a point at object-space `position` (no scale for
// pre-transformed vertices).
fn d3d9_fixed_point_size(input: VertexInput, position: vec3<f32>) -> f32 {
#if PRETRANSFORMED
    return d3d9_point_size(frame.point.x);
#else
    return d3d9_point_size(d3d9_point_scaled(length(view_position(input.instance, position))));
#endif
}

// The clip position of this vertex's corner: half the size in pixels each way.
fn d3d9_point_clip(clip: vec4<f32>, input: VertexInput, size: f32) -> vec4<f32> {
    let c = d3d9_point_corner(input) * (size * clip.w);
    return vec4<f32>(clip.x + c.x * frame.viewport.z, clip.y + c.y * frame.viewport.w, clip.z, clip.w);
}

// POINTSPRITEENABLE: the corner's sprite coordinate, (0, 0) top-left to (1, 1)
// bottom-right; else the stage's coordinate `t`.
fn d3d9_sprite_coord(input: VertexInput, t: vec4<f32>) -> vec4<f32> {
    if (frame.point.w == 0.0) {
        return t;
    }
    let c = d3d9_point_corner(input);
    return vec4<f32>(0.5 * (c.x + 1.0), 0.5 * (1.0 - c.y), 0.0, 1.0);
}
