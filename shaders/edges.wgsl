// Geometric antialiasing of 3D edges (see src/render/edges.rs). An edge quad covers, in each
// column (row) of an edge that is more horizontal (vertical), the pixel whose centre lies within
// 1/2 of the edge along the minor axis. That pixel, drawn with one sample, holds the colour of
// the side its centre lies on; the edge pass gives it the colour 4x MSAA would: the share w of
// the 4 standard sample positions that lie across the edge is blended in from the neighbour
// across the edge, by one bilinear sample taken w pixels towards it. Keep the structs in sync
// with src/render/gpu.rs.

struct EdgeUniform {
    frame_size: vec2<f32>,
    // The 3D views' box corner in frame pixels: views_color and views_depth are box-sized.
    views_origin: vec2<f32>,
};

@group(0) @binding(0) var<uniform> edges: EdgeUniform;
@group(0) @binding(1) var views_color: texture_2d<f32>;
// The depth as a plain float texture: GLSL has no texel fetch of depth textures.
@group(0) @binding(2) var views_depth: texture_2d<f32>;
@group(0) @binding(3) var bilinear: sampler;

struct VertexEdge {
    @location(0) pos: vec2<f32>,
    @location(1) z: f32,
    @location(2) axis: vec2<f32>,
    @location(3) line_a: vec3<f32>,
    @location(4) line_b: vec3<f32>,
};

struct Edge {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(linear) z: f32,
    @location(1) @interpolate(flat) axis: vec2<f32>,
    // A point on the line (xy) and its slope (z).
    @location(2) @interpolate(flat) line_a: vec3<f32>,
    @location(3) @interpolate(flat) line_b: vec3<f32>,
};

@vertex
fn vs_edge(v: VertexEdge) -> Edge {
    var out: Edge;
    let ndc = vec2<f32>(v.pos.x / edges.frame_size.x * 2.0 - 1.0, 1.0 - v.pos.y / edges.frame_size.y * 2.0);
    out.clip = vec4<f32>(ndc, 0.5, 1.0);
    out.z = v.z;
    out.axis = v.axis;
    out.line_a = v.line_a;
    out.line_b = v.line_b;
    return out;
}

// The pixel centre p minus the line (a point, slope) along the minor axis.
fn offset(p: vec2<f32>, line: vec3<f32>, axis: vec2<f32>) -> f32 {
    let along = p - line.xy;
    return dot(along, axis) - line.z * dot(along, vec2<f32>(1.0, 1.0) - axis);
}

// The standard 4x sample positions (Vulkan, D3D) relative to the pixel centre, y down.
const SAMPLES = array<vec2<f32>, 4>(
    vec2<f32>(-0.125, -0.375),
    vec2<f32>(0.375, -0.125),
    vec2<f32>(-0.375, 0.125),
    vec2<f32>(0.125, 0.375),
);

@fragment
fn fs_edge(in: Edge) -> @location(0) vec4<f32> {
    // The nearer of the quad's edges: d = pixel centre minus edge along the minor axis.
    let da = offset(in.clip.xy, in.line_a, in.axis);
    let db = offset(in.clip.xy, in.line_b, in.axis);
    let nearer_a = abs(da) <= abs(db);
    let d = select(db, da, nearer_a);
    let slope = select(in.line_b.z, in.line_a.z, nearer_a);
    let major_axis = vec2<f32>(1.0, 1.0) - in.axis;
    let texel = in.clip.xy - edges.views_origin;
    // d > 0: the centre lies past the edge along the axis, so the other side is behind it.
    let side = select(1.0, -1.0, d < 0.0);
    let across_texel = texel - side * in.axis;
    // The edge shows where the pixel or its neighbour across it holds nothing nearer than the
    // edge (whose depth is already pulled a little towards the eye): one of the two lies on
    // the edge's far side or its own surface, unless nearer geometry hides the edge.
    let here = textureLoad(views_depth, vec2<i32>(floor(texel)), 0).x;
    let there = textureLoad(views_depth, vec2<i32>(floor(across_texel)), 0).x;
    if abs(d) >= 0.5 || max(here, there) < in.z {
        discard;
    }
    // A sample s lies d + s.minor - slope * s.major from the edge: across it when the sign
    // differs from the centre's (|slope| <= 1 keeps every sample within 1/2 of the centre, so
    // pixels whose centre is further than 1/2 from the edge have none across).
    var across = 0.0;
    for (var k = 0; k < 4; k++) {
        let s = SAMPLES[k];
        let ds = d + dot(s, in.axis) - slope * dot(s, major_axis);
        across += select(0.0, 1.0, (ds < 0.0) != (d < 0.0));
    }
    if across == 0.0 {
        discard;
    }
    let w = across * 0.25;
    let at = texel - side * w * in.axis;
    return textureSampleLevel(views_color, bilinear, at / vec2<f32>(textureDimensions(views_color)), 0.0);
}
