//! A headless wgpu device on a software adapter (lavapipe or llvmpipe).
#![allow(dead_code)]

use eframe::egui_wgpu::{self, wgpu, RendererOptions, ScreenDescriptor};
use tiltlab::app::view::render::{read_back_rgba, readable_target, render_offscreen};
use tiltlab::app::view::scene::Mesh;

pub fn device() -> (wgpu::Device, wgpu::Queue, String) {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::VULKAN | wgpu::Backends::GL,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    });
    let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::LowPower,
        force_fallback_adapter: false,
        ..Default::default()
    }))
    .expect("no wgpu adapter: install mesa-vulkan-drivers (lavapipe), see scripts/setup.sh");
    let info = adapter.get_info();
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("tiltlab test"),
        required_limits:
            wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits()),
        ..Default::default()
    }))
    .expect("request_device");
    (device, queue, format!("{} ({:?})", info.name, info.backend))
}

/// Background of the test images (sRGB 24, 26, 32 as in the app).
pub const BACKGROUND: wgpu::Color = wgpu::Color {
    r: 0.009,
    g: 0.010,
    b: 0.014,
    a: 1.0,
};

pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Image {
    pub fn px(&self, x: i32, y: i32) -> [u8; 4] {
        let (x, y) = (
            x.clamp(0, self.width as i32 - 1) as u32,
            y.clamp(0, self.height as i32 - 1) as u32,
        );
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }

    /// Whether any pixel within `r` of (x, y) passes `f`.
    pub fn any_near(&self, x: f32, y: f32, r: i32, f: impl Fn([u8; 4]) -> bool) -> bool {
        (-r..=r)
            .any(|dy| (-r..=r).any(|dx| f(self.px(x.round() as i32 + dx, y.round() as i32 + dy))))
    }

    pub fn save(&self, path: &std::path::Path) {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        image::save_buffer(
            path,
            &self.rgba,
            self.width,
            self.height,
            image::ColorType::Rgba8,
        )
        .unwrap();
    }
}

pub fn render(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    mesh: &Mesh,
    view_proj: glam::Mat4,
    width: u32,
    height: u32,
) -> Image {
    let rgba = render_offscreen(device, queue, mesh, view_proj, width, height, BACKGROUND)
        .expect("render");
    Image {
        width,
        height,
        rgba,
    }
}

/// The thrust arrows' yellow (sRGB of linear (1, 0.85, 0)), lit or in shade.
pub fn is_thrust_yellow(p: [u8; 4]) -> bool {
    p[0] > 120 && p[1] > 100 && p[2] < 60 && (p[0] as i32 - p[1] as i32).abs() < 70
}

/// egui's tessellated frame `prims` (with the textures of `textures`, which
/// are then cleared: they count as handled) rendered by egui-wgpu's
/// renderer with `options` into a `w` x `h` RGBA8 image cleared to
/// [`BACKGROUND`], as the app's frame is.
pub fn render_egui(
    prims: &[egui::ClippedPrimitive],
    textures: &mut egui::TexturesDelta,
    pixels_per_point: f32,
    (w, h): (u32, u32),
    options: RendererOptions,
) -> Image {
    let (device, queue, _) = device();
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let mut renderer = egui_wgpu::Renderer::new(&device, format, options);
    for (id, deltas) in &textures.set {
        for delta in deltas {
            renderer.update_texture(&device, &queue, *id, delta);
        }
    }
    textures.clear();
    let screen = ScreenDescriptor {
        size_in_pixels: [w, h],
        pixels_per_point,
    };
    let size = wgpu::Extent3d {
        width: w,
        height: h,
        depth_or_array_layers: 1,
    };
    let target = readable_target(&device, "egui test frame", size, format);
    let view = target.create_view(&Default::default());
    let mut encoder = device.create_command_encoder(&Default::default());
    let extra = renderer.update_buffers(&device, &queue, &mut encoder, prims, &screen);
    assert!(extra.is_empty());
    {
        let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: None,
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(BACKGROUND),
                    store: wgpu::StoreOp::Store,
                },
            })],
            ..Default::default()
        });
        renderer.render(&mut pass.forget_lifetime(), prims, &screen);
    }
    let rgba = read_back_rgba(&device, &queue, encoder, &target).unwrap();
    Image {
        width: w,
        height: h,
        rgba,
    }
}
