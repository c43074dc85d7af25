//! Offscreen rendering and readback: a scene into an RGBA8 image (`shlab
//! render`, the reference images), and the GPU's SH irradiance on a grid of
//! normals (held against `sh` on the CPU in the tests).

use super::{FLOAT_FORMAT, RenderError, Renderer, TARGET_FORMAT, bindings, pipelines, texture_2d};
use shlab_core::scene::Scene;
use shlab_core::sh::Window;

impl Renderer {
    /// Renders offscreen and reads back RGBA8 (sRGB-encoded) rows.
    pub fn render_to_rgba8(&mut self, scene: &Scene, width: u32, height: u32) -> Result<Vec<u8>, RenderError> {
        let texture = texture_2d(
            &self.device,
            "offscreen",
            width,
            height,
            TARGET_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let view = texture.create_view(&Default::default());
        self.render(scene, &view, width, height)?;
        self.read_texture(&texture, width, height, 4)
    }

    /// SH irradiance of the uploaded coefficients evaluated by the GPU on a
    /// `width`×`height` equirect grid of normals (probe frame), read back.
    pub fn sh_irradiance_map(
        &mut self,
        order: usize,
        window: Window,
        width: u32,
        height: u32,
    ) -> Result<Vec<[f32; 4]>, RenderError> {
        if self.irradiance_map.is_none() {
            self.irradiance_map = Some(pipelines::build_irradiance_map(&self.device, &self.sources)?);
        }
        self.upload_sh(order, window);
        self.write_globals(&Scene::default(), (1, 1), (width, height));
        let (layout, pipeline) = self.irradiance_map.as_ref().expect("built above");
        let bind_group = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("irradiance map"),
            layout,
            entries: &[
                wgpu::BindGroupEntry { binding: bindings::GLOBALS_BINDING, resource: self.globals.as_entire_binding() },
                wgpu::BindGroupEntry { binding: bindings::SH_BINDING, resource: self.sh_buffer.as_entire_binding() },
            ],
        });
        let texture = texture_2d(
            &self.device,
            "irradiance map",
            width,
            height,
            FLOAT_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let view = texture.create_view(&Default::default());
        let mut encoder = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("irradiance map"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &bind_group, &[]);
            pass.draw(0..3, 0..1);
        }
        self.queue.submit([encoder.finish()]);
        let bytes = self.read_texture(&texture, width, height, 16)?;
        Ok(bytemuck::pod_collect_to_vec::<u8, [f32; 4]>(&bytes))
    }

    fn read_texture(
        &self,
        texture: &wgpu::Texture,
        width: u32,
        height: u32,
        texel_bytes: u32,
    ) -> Result<Vec<u8>, RenderError> {
        read_texture(&self.device, &self.queue, texture, width, height, texel_bytes)
    }
}

/// Copies `texture` (`texel_bytes` per texel) into memory, rows unpadded.
pub fn read_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    width: u32,
    height: u32,
    texel_bytes: u32,
) -> Result<Vec<u8>, RenderError> {
    let row = width * texel_bytes;
    let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: (padded * height) as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
    queue.submit([encoder.finish()]);
    let (sender, receiver) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = sender.send(r);
    });
    let failed = |reason: String| RenderError::Readback { reason };
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| failed(format!("GPU poll: {e}")))?;
    receiver.recv().map_err(|e| failed(e.to_string()))?.map_err(|e| failed(e.to_string()))?;
    let data = buffer.get_mapped_range(..).map_err(|e| failed(format!("mapping: {e}")))?;
    let mut out = Vec::with_capacity((row * height) as usize);
    for r in 0..height {
        let start = (r * padded) as usize;
        out.extend_from_slice(&data[start..start + row as usize]);
    }
    drop(data);
    buffer.unmap();
    Ok(out)
}
