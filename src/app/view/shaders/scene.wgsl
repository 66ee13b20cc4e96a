// Tiltlab 3D scene: per-vertex colour, one directional light, unlit where the
// normal is zero (lines, grid, trail).

struct Uniforms {
    view_proj: mat4x4<f32>,
    // xyz: direction toward the light (world, unit); w: ambient share.
    light: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = u.view_proj * vec4<f32>(v.position, 1.0);
    out.normal = v.normal;
    out.color = v.color;
    return out;
}

@fragment
fn fs_main(v: VertexOut) -> @location(0) vec4<f32> {
    let n_len = length(v.normal);
    if (n_len < 1e-4) {
        return v.color;
    }
    let n = v.normal / n_len;
    // Two-sided diffuse: thin discs are seen from both sides.
    let diffuse = abs(dot(n, u.light.xyz));
    let shade = u.light.w + (1.0 - u.light.w) * diffuse;
    return vec4<f32>(v.color.rgb * shade, v.color.a);
}
