use glam::{Mat4, Quat, Vec2, Vec3};
use serde::{Deserialize, Serialize};

/// A perspective camera, right-handed, depth in [0, 1] as wgpu wants. Level (no roll) its up
/// is world +y made perpendicular to the line of sight; `roll_deg` turns it about that line.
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
    /// Rotation about the line of sight, in degrees, counter-clockwise as the viewer sees it
    /// (the picture turns clockwise).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub roll_deg: f32,
}

fn is_zero(value: &f32) -> bool {
    *value == 0.0
}

impl Camera {
    fn default_near() -> f32 {
        0.05
    }

    fn default_far() -> f32 {
        200.0
    }

    /// The view's up vector: world +y made perpendicular to the line of sight (world -z when
    /// looking straight down or up), turned by the roll.
    pub fn up(&self) -> Vec3 {
        let forward = (self.look_at - self.eye).normalize();
        let level = (Vec3::Y - Vec3::Y.dot(forward) * forward).normalize_or(Vec3::NEG_Z);
        // Counter-clockwise about the line of sight as the viewer sees it: a right-handed
        // turn about -forward.
        Quat::from_axis_angle(-forward, self.roll_deg.to_radians()) * level
    }

    pub fn view_from_world(&self) -> Mat4 {
        Mat4::look_at_rh(self.eye, self.look_at, self.up())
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
