use glam::{Mat4, Vec2, Vec3};
use serde::{Deserialize, Serialize};

/// A perspective camera whose up is world +y: right-handed, depth in [0, 1] as wgpu wants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    pub eye: Vec3,
    pub look_at: Vec3,
    /// Vertical field of view, in degrees.
    pub fov_y_deg: f32,
    #[serde(default = "Camera::default_near")]
    pub near: f32,
    #[serde(default = "Camera::default_far")]
    pub far: f32,
}

impl Camera {
    fn default_near() -> f32 {
        0.05
    }

    fn default_far() -> f32 {
        200.0
    }

    /// The view's up vector: world +y made perpendicular to the line of sight (the camera
    /// has no roll).
    pub fn up(&self) -> Vec3 {
        let forward = (self.look_at - self.eye).normalize();
        (Vec3::Y - Vec3::Y.dot(forward) * forward).normalize_or(Vec3::Z)
    }

    pub fn view_from_world(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.look_at, Vec3::Y)
    }

    pub fn clip_from_view(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh(self.fov_y_deg.to_radians(), aspect, self.near, self.far)
    }

    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        self.clip_from_view(aspect) * self.view_from_world()
    }

    /// Where a world point lands in a `size` pixel image (x right, y down, origin top-left),
    /// or `None` when it is on or behind the eye's plane.
    pub fn project_to_pixels(&self, point: Vec3, size: Vec2) -> Option<Vec2> {
        let clip = self.clip_from_world(size.x / size.y) * point.extend(1.0);
        if clip.w <= f32::EPSILON {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(Vec2::new(
            (ndc.x + 1.0) * 0.5 * size.x,
            (1.0 - ndc.y) * 0.5 * size.y,
        ))
    }
}
