// The scene shader of slerpscope: lit meshes (keys, models, axes), translucent surfaces with
// a procedural coordinate grid, curves as lit tubes generated in the vertex shader from a
// storage buffer of curve points, and thin lines from the same buffer.
//
// CPU mirror: src/render/scene_shader.rs (the uniform layouts and the tube vertex
// construction, used by the geometry tests).

struct Light {
    // xyz: direction towards the light (world), w: intensity
    dir: vec4<f32>,
    color: vec4<f32>,
};

struct Globals {
    view_proj: mat4x4<f32>,
    // xyz: eye position; w: 1 for an orthographic camera
    eye: vec4<f32>,
    // xyz: viewing direction (eye → target), for orthographic cameras
    view_dir: vec4<f32>,
    lights: array<Light, 3>,
    // rgb: ambient colour (linear); a: specular strength
    ambient: vec4<f32>,
};

struct Draw {
    model: mat4x4<f32>,
    // the inverse transpose of the model's linear part (columns), for normals
    normal_matrix: mat4x4<f32>,
    // linear RGB and opacity
    color: vec4<f32>,
    // x: tube radius, y: tube sides, z: number of curve points, w: flags
    //   flags bit 0: use per-vertex colour; bit 1: draw the grid (surfaces)
    params: vec4<f32>,
    // rgb: grid colour (linear), a: grid opacity
    grid: vec4<f32>,
};

struct CurvePoint {
    pos: vec4<f32>,
    // a reference direction for the tube frame (the surface normal for curves on surfaces)
    nref: vec4<f32>,
    color: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;
@group(1) @binding(0) var<uniform> draw: Draw;
@group(1) @binding(1) var<storage, read> points: array<CurvePoint>;

struct VOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
    @location(3) uv: vec2<f32>,
};

// The vertex shaders choose by `has_flag` with `select`, not `if`: Mesa's lavapipe (22.x)
// specialises a shader on the uniforms an `if` reads and compiles it again at every bind of
// a pipeline or bind group, keeping every copy until the pipeline is destroyed; the viewer
// grew by 2 MB a frame (issue 9; tests/it/window.rs checks it).
fn has_flag(bit: u32) -> bool {
    return (u32(draw.params.w) & bit) != 0u;
}

// ---------------------------------------------------------------------------------------
// Meshes

struct VIn {
    @location(0) pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
};

@vertex
fn vs_mesh(v: VIn) -> VOut {
    var o: VOut;
    let w = draw.model * vec4<f32>(v.pos, 1.0);
    o.world = w.xyz;
    o.clip = globals.view_proj * w;
    o.normal = (draw.normal_matrix * vec4<f32>(v.normal, 0.0)).xyz;
    o.color = select(draw.color, v.color, has_flag(1u));
    o.uv = v.uv;
    return o;
}

// ---------------------------------------------------------------------------------------
// Tubes: segment i of a curve of `count` points is a ring of `sides` quads between points i
// and i+1; vertex_index = (i * sides + side) * 6 + corner.

fn safe_normalize(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let l = length(v);
    if l > 1e-20 {
        return v / l;
    }
    return fallback;
}

// A unit vector perpendicular to t.
fn any_perpendicular(t: vec3<f32>) -> vec3<f32> {
    var a = vec3<f32>(1.0, 0.0, 0.0);
    if abs(t.x) > 0.8 {
        a = vec3<f32>(0.0, 1.0, 0.0);
    }
    return normalize(cross(t, a));
}

// The unit tangent at point `ring` (central difference, one-sided at the ends).
fn curve_tangent(ring: u32, count: u32) -> vec3<f32> {
    let prev = points[select(ring - 1u, 0u, ring == 0u)].pos.xyz;
    let next = points[min(ring + 1u, count - 1u)].pos.xyz;
    return safe_normalize(next - prev, vec3<f32>(0.0, 0.0, 1.0));
}

@vertex
fn vs_tube(@builtin(vertex_index) vi: u32) -> VOut {
    let sides = u32(draw.params.y);
    let count = u32(draw.params.z);
    let per_seg = sides * 6u;
    let seg = vi / per_seg;
    let r = vi % per_seg;
    let quad = r / 6u;
    let corner = r % 6u;
    var dring = array<u32, 6>(0u, 1u, 1u, 0u, 1u, 0u);
    var dside = array<u32, 6>(0u, 0u, 1u, 0u, 1u, 1u);
    let ring = min(seg + dring[corner], count - 1u);
    let side = (quad + dside[corner]) % sides;

    let p = points[ring].pos.xyz;
    let t = curve_tangent(ring, count);
    let nref = points[ring].nref.xyz;
    let b = safe_normalize(nref - dot(nref, t) * t, any_perpendicular(t));
    let n = cross(t, b);
    let ang = f32(side) / f32(sides) * 6.283185307179586;
    let dir = cos(ang) * n + sin(ang) * b;

    var o: VOut;
    let w = draw.model * vec4<f32>(p + draw.params.x * dir, 1.0);
    o.world = w.xyz;
    o.clip = globals.view_proj * w;
    o.normal = (draw.normal_matrix * vec4<f32>(dir, 0.0)).xyz;
    o.color = select(draw.color, points[ring].color, has_flag(1u));
    o.uv = vec2<f32>(0.0, 0.0);
    return o;
}

// Thin lines: a line strip through the curve points.
@vertex
fn vs_line(@builtin(vertex_index) vi: u32) -> VOut {
    let count = u32(draw.params.z);
    let i = min(vi, count - 1u);
    var o: VOut;
    let w = draw.model * vec4<f32>(points[i].pos.xyz, 1.0);
    o.world = w.xyz;
    o.clip = globals.view_proj * w;
    o.normal = vec3<f32>(0.0, 0.0, 0.0);
    o.color = select(draw.color, points[i].color, has_flag(1u));
    o.uv = vec2<f32>(0.0, 0.0);
    return o;
}

// ---------------------------------------------------------------------------------------
// Shading

fn view_vector(world: vec3<f32>) -> vec3<f32> {
    if globals.eye.w > 0.5 {
        return -normalize(globals.view_dir.xyz);
    }
    return normalize(globals.eye.xyz - world);
}

// Two-sided Blinn–Phong with three directional lights and an ambient term (linear RGB).
fn shade(base: vec3<f32>, normal_in: vec3<f32>, world: vec3<f32>, front: bool) -> vec3<f32> {
    var n = safe_normalize(normal_in, vec3<f32>(0.0, 0.0, 1.0));
    if !front {
        n = -n;
    }
    let v = view_vector(world);
    var c = globals.ambient.rgb * base;
    for (var i = 0u; i < 3u; i = i + 1u) {
        let l = normalize(globals.lights[i].dir.xyz);
        let k = globals.lights[i].dir.w;
        let diff = max(dot(n, l), 0.0);
        let h = normalize(l + v);
        // (n·h)^48 by squaring (pow is expensive on software rasterisers)
        let s1 = max(dot(n, h), 0.0);
        let s2 = s1 * s1;
        let s4 = s2 * s2;
        let s8 = s4 * s4;
        let s16 = s8 * s8;
        let spec = s16 * s16 * s16 * globals.ambient.a;
        c = c + k * globals.lights[i].color.rgb * (base * diff + vec3<f32>(spec));
    }
    return c;
}

@fragment
fn fs_lit(in: VOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return vec4<f32>(shade(in.color.rgb, in.normal, in.world, front), in.color.a);
}

@fragment
fn fs_flat(in: VOut) -> @location(0) vec4<f32> {
    return in.color;
}

// Surfaces: lit, translucent, with grid lines where uv crosses an integer (anti-aliased by
// the screen-space derivative of uv).
@fragment
fn fs_surface(in: VOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var base = in.color.rgb;
    var alpha = in.color.a;
    if has_flag(2u) {
        let d = abs(fract(in.uv - vec2<f32>(0.5)) - vec2<f32>(0.5)) / max(fwidth(in.uv), vec2<f32>(1e-6));
        let line = 1.0 - clamp(min(d.x, d.y) - 0.25, 0.0, 1.0);
        base = mix(base, draw.grid.rgb, line);
        alpha = mix(alpha, max(alpha, draw.grid.a), line);
    }
    return vec4<f32>(shade(base, in.normal, in.world, front), alpha);
}
