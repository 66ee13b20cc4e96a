//! GPU side of the 3D view: one shader, a triangle and a line pipeline, and a
//! vertex buffer refilled every frame. The same [`SceneRenderer`] draws into
//! egui's render pass (through a paint callback) and into the offscreen
//! target of the image tests, so the tests exercise the app's own render path.

use eframe::egui_wgpu::{self, wgpu};
use glam::Mat4;
use wgpu::util::DeviceExt;

#[cfg(not(target_arch = "wasm32"))]
use crate::app::error::AppError;
use crate::app::view::scene::{Mesh, Vertex};

/// The scene shader (validated by naga in a test).
pub const SCENE_WGSL: &str = include_str!("shaders/scene.wgsl");

/// Depth format of the 3D view (eframe's `depth_buffer = 32`).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Uniforms {
    view_proj: [[f32; 4]; 4],
    light: [f32; 4],
}

/// Pipelines and buffers, made once.
pub struct SceneRenderer {
    triangles: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
    uniform_buffer: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    vertex_buffer: wgpu::Buffer,
    vertex_capacity: u64,
    triangle_count: u32,
    line_count: u32,
}

impl SceneRenderer {
    /// Builds the pipelines for a colour target format and an optional depth format.
    pub fn new(
        device: &wgpu::Device,
        color_format: wgpu::TextureFormat,
        depth_format: Option<wgpu::TextureFormat>,
    ) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("tiltlab scene"),
            source: wgpu::ShaderSource::Wgsl(SCENE_WGSL.into()),
        });
        let bgl = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("tiltlab scene uniforms"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("tiltlab scene"),
            bind_group_layouts: &[Some(&bgl)],
            immediate_size: 0,
        });
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        let mesh_buffers = [Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &attributes,
        })];
        // The triangles' and the lines' pipelines (depth-tested, blended)
        // differ only in their topology.
        let pipeline = |topology, label| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(label),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &mesh_buffers,
                },
                primitive: wgpu::PrimitiveState {
                    topology,
                    cull_mode: None,
                    ..Default::default()
                },
                depth_stencil: depth_format.map(|format| wgpu::DepthStencilState {
                    format,
                    depth_write_enabled: Some(true),
                    depth_compare: Some(wgpu::CompareFunction::Less),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format: color_format,
                        blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let triangles = pipeline(wgpu::PrimitiveTopology::TriangleList, "tiltlab triangles");
        let lines = pipeline(wgpu::PrimitiveTopology::LineList, "tiltlab lines");
        let uniform_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("tiltlab uniforms"),
            contents: bytemuck::bytes_of(&Uniforms {
                view_proj: Mat4::IDENTITY.to_cols_array_2d(),
                light: [0.0, 1.0, 0.0, 0.4],
            }),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("tiltlab uniforms"),
            layout: &bgl,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform_buffer.as_entire_binding(),
            }],
        });
        let vertex_capacity = 1 << 16;
        let vertex_buffer = Self::vertex_buffer(device, vertex_capacity);
        Self {
            triangles,
            lines,
            uniform_buffer,
            bind_group,
            vertex_buffer,
            vertex_capacity,
            triangle_count: 0,
            line_count: 0,
        }
    }

    fn vertex_buffer(device: &wgpu::Device, vertices: u64) -> wgpu::Buffer {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("tiltlab vertices"),
            size: vertices * size_of::<Vertex>() as u64,
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        })
    }

    /// Uploads a frame's geometry and camera. The view's background is the
    /// pass's own: the frame's clear (the whole window's one colour,
    /// [`crate::app::style::BACKGROUND`]) in the app, the clear of
    /// [`render_offscreen`] in the image tests.
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        mesh: &Mesh,
        view_proj: Mat4,
    ) {
        let light = glam::Vec3::new(0.35, 1.0, 0.55).normalize();
        let u = Uniforms {
            view_proj: view_proj.to_cols_array_2d(),
            light: [light.x, light.y, light.z, 0.35],
        };
        queue.write_buffer(&self.uniform_buffer, 0, bytemuck::bytes_of(&u));
        let needed = (mesh.triangles.len() + mesh.lines.len()) as u64;
        if needed > self.vertex_capacity {
            self.vertex_capacity = needed.next_power_of_two();
            self.vertex_buffer = Self::vertex_buffer(device, self.vertex_capacity);
        }
        queue.write_buffer(
            &self.vertex_buffer,
            0,
            bytemuck::cast_slice(&mesh.triangles),
        );
        let line_offset = (mesh.triangles.len() * size_of::<Vertex>()) as u64;
        queue.write_buffer(
            &self.vertex_buffer,
            line_offset,
            bytemuck::cast_slice(&mesh.lines),
        );
        self.triangle_count = mesh.triangles.len() as u32;
        self.line_count = mesh.lines.len() as u32;
    }

    /// Draws the last prepared frame into a pass.
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_vertex_buffer(0, self.vertex_buffer.slice(..));
        if self.line_count > 0 {
            pass.set_pipeline(&self.lines);
            pass.draw(
                self.triangle_count..self.triangle_count + self.line_count,
                0..1,
            );
        }
        if self.triangle_count > 0 {
            pass.set_pipeline(&self.triangles);
            pass.draw(0..self.triangle_count, 0..1);
        }
    }
}

/// One frame's scene for egui's paint callback: the geometry and the camera.
pub struct SceneCallback {
    pub mesh: std::sync::Arc<Mesh>,
    pub view_proj: Mat4,
}

impl egui_wgpu::CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &egui_wgpu::ScreenDescriptor,
        _encoder: &mut wgpu::CommandEncoder,
        resources: &mut egui_wgpu::CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(r) = resources.get_mut::<SceneRenderer>() {
            r.prepare(device, queue, &self.mesh, self.view_proj);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        pass: &mut wgpu::RenderPass<'static>,
        resources: &egui_wgpu::CallbackResources,
    ) {
        if let Some(r) = resources.get::<SceneRenderer>() {
            r.paint(pass);
        }
    }
}

/// Renders `mesh` offscreen at `width` x `height` into RGBA8 (sRGB) pixels,
/// through [`SceneRenderer`], on a background colour. Used by the image tests
/// and `tiltlab-app --screenshot`.
#[cfg(not(target_arch = "wasm32"))]
pub fn render_offscreen(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    mesh: &Mesh,
    view_proj: Mat4,
    width: u32,
    height: u32,
    background: wgpu::Color,
) -> Result<Vec<u8>, AppError> {
    let format = wgpu::TextureFormat::Rgba8UnormSrgb;
    let mut renderer = SceneRenderer::new(device, format, Some(DEPTH_FORMAT));
    renderer.prepare(device, queue, mesh, view_proj);
    let size = wgpu::Extent3d {
        width,
        height,
        depth_or_array_layers: 1,
    };
    let target = readable_target(device, "tiltlab offscreen", size, format);
    let depth = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("tiltlab offscreen depth"),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: DEPTH_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        view_formats: &[],
    });
    let view = target.create_view(&Default::default());
    let depth_view = depth.create_view(&Default::default());
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("tiltlab offscreen"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(background),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            ..Default::default()
        });
        renderer.paint(&mut pass);
    }
    read_back_rgba(device, queue, encoder, &target)
}

/// A 2D texture to render into and read back with [`read_back_rgba`].
#[cfg(not(target_arch = "wasm32"))]
pub fn readable_target(
    device: &wgpu::Device,
    label: &str,
    size: wgpu::Extent3d,
    format: wgpu::TextureFormat,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size,
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// Submits `encoder` with a copy of `target` (an RGBA8 texture with
/// `COPY_SRC`) after its work, waits for the GPU and returns the texture's
/// pixels, rows top to bottom, without wgpu's row padding.
#[cfg(not(target_arch = "wasm32"))]
pub fn read_back_rgba(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    mut encoder: wgpu::CommandEncoder,
    target: &wgpu::Texture,
) -> Result<Vec<u8>, AppError> {
    let size = target.size();
    let (width, height) = (size.width, size.height);
    let padded_row = (width * 4).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("tiltlab readback"),
        size: u64::from(padded_row) * u64::from(height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture: target,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &readback,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded_row),
                rows_per_image: Some(height),
            },
        },
        size,
    );
    queue.submit([encoder.finish()]);
    let slice = readback.slice(..);
    slice.map_async(wgpu::MapMode::Read, |_| {});
    device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: Some(std::time::Duration::from_secs(60)),
        })
        .map_err(|e| AppError::Platform(format!("waiting for the GPU: {e}")))?;
    let data = slice
        .get_mapped_range()
        .map_err(|e| AppError::Platform(format!("reading back: {e}")))?;
    let mut pixels = Vec::with_capacity((width * height * 4) as usize);
    for row in 0..height {
        let start = (row * padded_row) as usize;
        pixels.extend_from_slice(&data[start..start + (width * 4) as usize]);
    }
    Ok(pixels)
}
