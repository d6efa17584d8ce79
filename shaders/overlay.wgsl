// The 2D overlay in pixels (origin top-left, y down): solid triangles (fs_solid), antialiased
// strokes (fs_stroke) and glyph quads
// that read coverage from the glyph atlas (fs_text). Keep the structs in sync with
// src/render/gpu.rs.

struct OverlayUniform {
    target_size: vec2<f32>,
    pad: vec2<f32>,
};

@group(0) @binding(0) var<uniform> overlay: OverlayUniform;
@group(0) @binding(1) var atlas: texture_2d<f32>;

struct VertexOverlay {
    @location(0) pos: vec2<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) z: f32,
    @location(3) color: vec4<f32>,
};

struct Flat {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_overlay(v: VertexOverlay) -> Flat {
    var out: Flat;
    let p = v.pos;
    let ndc = vec2<f32>(p.x / overlay.target_size.x * 2.0 - 1.0, 1.0 - p.y / overlay.target_size.y * 2.0);
    out.clip = vec4<f32>(ndc, v.z, 1.0);
    out.uv = v.uv;
    out.color = v.color;
    return out;
}

@fragment
fn fs_solid(in: Flat) -> @location(0) vec4<f32> {
    return in.color;
}

struct Stroke {
    @location(0) color: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

// Antialiased strokes: uv = (distance from the centre line, half width) in pixels, coverage
// clamp(half width + 1/2 - |distance|, 0, 1). A partly covered fragment writes its depth a hair
// further away so that a fully covered fragment of the same stroke may still replace it, while
// two fragments of one stroke never both blend where it is solid.
@fragment
fn fs_stroke(in: Flat) -> Stroke {
    let coverage = clamp(in.uv.y + 0.5 - abs(in.uv.x), 0.0, 1.0);
    if coverage <= 0.0 {
        discard;
    }
    var out: Stroke;
    out.color = vec4<f32>(in.color.rgb, in.color.a * coverage);
    out.depth = in.clip.z + select(1e-6, 0.0, coverage >= 1.0);
    return out;
}

// Glyph quads map texels 1:1 onto pixels, so the pixel centre's uv names one texel. The coverage
// is reshaped so that blending in linear light looks like the sRGB-space blending fonts are
// designed for: dark text keeps its weight, light text is not bloated.
@fragment
fn fs_text(in: Flat) -> @location(0) vec4<f32> {
    let coverage = textureLoad(atlas, vec2<i32>(floor(in.uv)), 0).r;
    let luminance = dot(in.color.rgb, vec3<f32>(0.2126, 0.7152, 0.0722));
    let dark = 1.0 - pow(1.0 - coverage, 1.8);
    let light = pow(coverage, 1.25);
    let a = mix(dark, light, smoothstep(0.1, 0.6, luminance));
    return vec4<f32>(in.color.rgb, in.color.a * a);
}
