// Lit 3D geometry: world-space vertices of placed meshes and swept tubes, built on the CPU
// (vs_lit), shaded by fs_lit. World space is z up. Keep the structs in sync with src/render/gpu.rs.

struct SceneUniform {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    key_dir: vec4<f32>,
};

@group(0) @binding(0) var<uniform> scene: SceneUniform;

struct Lit {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

// A vertex built on the CPU: world position, normal (any length), linear colour.
struct VertexLit {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_lit(v: VertexLit) -> Lit {
    var out: Lit;
    out.clip = scene.view_proj * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.color = v.color;
    return out;
}

// Headlight + key light: Lambert diffuse, a Blinn-Phong highlight, and a hemispherical ambient
// (brighter for normals facing +z), all in linear light.
@fragment
fn fs_lit(in: Lit) -> @location(0) vec4<f32> {
    let len = length(in.normal);
    let n = select(vec3<f32>(0.0, 0.0, 1.0), in.normal / len, len > 1e-20);
    let to_eye = normalize(scene.eye.xyz - in.world);
    let key = scene.key_dir.xyz;
    let ambient = 0.16 + 0.10 * (0.5 + 0.5 * n.z);
    let key_diffuse = 0.62 * max(dot(n, key), 0.0);
    let head_diffuse = 0.30 * max(dot(n, to_eye), 0.0);
    let half_vec = normalize(key + to_eye);
    // (n . h)^48 by repeated squaring: pow() is exp2(log2()) and costs CPU rasterisers dearly.
    let h1 = max(dot(n, half_vec), 0.0);
    let h2 = h1 * h1;
    let h4 = h2 * h2;
    let h8 = h4 * h4;
    let h16 = h8 * h8;
    let highlight = 0.22 * h16 * h16 * h16;
    let rgb = in.color.rgb * (ambient + key_diffuse + head_diffuse) + vec3<f32>(highlight);
    return vec4<f32>(rgb, in.color.a);
}
