// Lit 3D geometry: instanced unit meshes (vs_mesh) and swept tube segments (vs_tube), both shaded
// by fs_lit. World space is z up. Keep the structs in sync with src/render/gpu.rs.

struct SceneUniform {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    key_dir: vec4<f32>,
};

@group(0) @binding(0) var<uniform> scene: SceneUniform;

struct VertexMesh {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

// Rows of the instance's 3x4 affine transform, and its linear colour with straight alpha.
struct InstanceMesh {
    @location(2) row0: vec4<f32>,
    @location(3) row1: vec4<f32>,
    @location(4) row2: vec4<f32>,
    @location(5) color: vec4<f32>,
};

struct Lit {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_mesh(v: VertexMesh, inst: InstanceMesh) -> Lit {
    let p = vec4<f32>(v.position, 1.0);
    let world = vec3<f32>(dot(inst.row0, p), dot(inst.row1, p), dot(inst.row2, p));
    // Normals transform by the cofactor matrix det(M) M^-T = [b x c, c x a, a x b] of the linear
    // part M = [a b c]; the sign of det(M) keeps them outward for mirrored instances.
    let a = vec3<f32>(inst.row0.x, inst.row1.x, inst.row2.x);
    let b = vec3<f32>(inst.row0.y, inst.row1.y, inst.row2.y);
    let c = vec3<f32>(inst.row0.z, inst.row1.z, inst.row2.z);
    let cofactor = mat3x3<f32>(cross(b, c), cross(c, a), cross(a, b));
    let det = dot(a, cross(b, c));
    var out: Lit;
    out.clip = scene.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    out.normal = select(1.0, -1.0, det < 0.0) * (cofactor * v.normal);
    out.color = inst.color;
    return out;
}

struct VertexTube {
    // (cos t, sin t) around the ring, and which end of the segment (0 or 1).
    @location(0) ring: vec3<f32>,
};

// The two ring records a segment joins: centre + radius, tangent + run-end flag, side vector,
// linear colour.
struct TubeEnds {
    @location(1) a_pos: vec4<f32>,
    @location(2) a_tangent: vec4<f32>,
    @location(3) a_side: vec4<f32>,
    @location(4) a_color: vec4<f32>,
    @location(5) b_pos: vec4<f32>,
    @location(6) b_tangent: vec4<f32>,
    @location(7) b_side: vec4<f32>,
    @location(8) b_color: vec4<f32>,
};

@vertex
fn vs_tube(v: VertexTube, e: TubeEnds) -> Lit {
    var out: Lit;
    let at_b = v.ring.z > 0.5;
    let centre = select(e.a_pos, e.b_pos, at_b);
    let tangent = select(e.a_tangent.xyz, e.b_tangent.xyz, at_b);
    let side = select(e.a_side.xyz, e.b_side.xyz, at_b);
    let n = v.ring.x * side + v.ring.y * cross(tangent, side);
    let world = centre.xyz + centre.w * n;
    out.world = world;
    out.normal = n;
    out.color = e.a_color;
    // The segment from the last ring of a run to the first ring of the next is not drawn:
    // every vertex lands on one point beyond the far plane.
    out.clip = select(scene.view_proj * vec4<f32>(world, 1.0), vec4<f32>(0.0, 0.0, 2.0, 1.0), e.a_tangent.w > 0.5);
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
    let highlight = 0.22 * pow(max(dot(n, half_vec), 0.0), 48.0);
    let rgb = in.color.rgb * (ambient + key_diffuse + head_diffuse) + vec3<f32>(highlight);
    return vec4<f32>(rgb, in.color.a);
}
