//! The built-in room, the paper's set-up: its walls, pillars and bench, and the default
//! scene they make (its own generator; `make scenes` writes the same room as a .glb).

use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

use super::{Floor, Light, Scene, Screen, PAPER_VERTEX_COUNT};
use crate::geometry::Camera;

/// The walls: a back wall at z = -depth/2 and two side walls, standing on y = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Room {
    pub width: f32,
    pub depth: f32,
    pub height: f32,
    /// Linear RGB.
    pub wall_color: Vec3,
}

impl Room {
    /// The back, left and right walls, each counter-clockwise seen from inside the room.
    pub fn walls(&self) -> [[Vec3; 4]; 3] {
        let (hw, hd, h) = (self.width / 2.0, self.depth / 2.0, self.height);
        let v = Vec3::new;
        [
            [
                v(-hw, 0., -hd),
                v(hw, 0., -hd),
                v(hw, h, -hd),
                v(-hw, h, -hd),
            ],
            [
                v(-hw, 0., hd),
                v(-hw, 0., -hd),
                v(-hw, h, -hd),
                v(-hw, h, hd),
            ],
            [v(hw, 0., -hd), v(hw, 0., hd), v(hw, h, hd), v(hw, h, -hd)],
        ]
    }
}

/// A vertical cylinder standing on y = 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pillar {
    pub base: Vec3,
    pub radius: f32,
    pub height: f32,
    pub color: Vec3,
}

/// An axis-aligned box: `center` of its bottom face, and its `size`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bench {
    pub center: Vec3,
    pub size: Vec3,
    pub color: Vec3,
}

impl Bench {
    /// The box's faces but the bottom one (it stands on the floor), each counter-clockwise
    /// seen from outside.
    pub fn faces(&self) -> [[Vec3; 4]; 5] {
        let h = self.size * 0.5;
        let c = self.center + Vec3::Y * h.y;
        let corner = |x: f32, y: f32, z: f32| c + Vec3::new(x * h.x, y * h.y, z * h.z);
        [
            [
                corner(-1., -1., 1.),
                corner(1., -1., 1.),
                corner(1., 1., 1.),
                corner(-1., 1., 1.),
            ],
            [
                corner(1., -1., -1.),
                corner(-1., -1., -1.),
                corner(-1., 1., -1.),
                corner(1., 1., -1.),
            ],
            [
                corner(1., -1., 1.),
                corner(1., -1., -1.),
                corner(1., 1., -1.),
                corner(1., 1., 1.),
            ],
            [
                corner(-1., -1., -1.),
                corner(-1., -1., 1.),
                corner(-1., 1., 1.),
                corner(-1., 1., -1.),
            ],
            [
                corner(-1., 1., 1.),
                corner(1., 1., 1.),
                corner(1., 1., -1.),
                corner(-1., 1., -1.),
            ],
        ]
    }
}

impl Default for Scene {
    fn default() -> Self {
        let (width, depth, height) = (12.0, 14.0, 6.0);
        let wall_z = -depth / 2.0 + 0.01;
        let (half_w, bottom, top) = (3.2, 1.2, 1.2 + 3.6);
        let pillar = |x: f32, z: f32| Pillar {
            base: Vec3::new(x, 0.0, z),
            radius: 0.35,
            height,
            color: Vec3::new(0.62, 0.58, 0.52),
        };
        Self {
            room: Room {
                width,
                depth,
                height,
                wall_color: Vec3::new(0.30, 0.32, 0.38),
            },
            floor: Floor {
                point: Vec3::ZERO,
                normal: Vec3::Y,
                size: Vec2::new(width, depth),
                reflectivity: 0.45,
                color: Vec3::new(0.42, 0.40, 0.38),
                roughness: 0.0,
                fresnel_f0: None,
            },
            screen: Screen {
                corners: [
                    Vec3::new(-half_w, top, wall_z),
                    Vec3::new(half_w, top, wall_z),
                    Vec3::new(half_w, bottom, wall_z),
                    Vec3::new(-half_w, bottom, wall_z),
                ],
            },
            other_screens: Vec::new(),
            other_mirrors: Vec::new(),
            pillars: vec![
                pillar(-4.5, -5.0),
                pillar(4.5, -5.0),
                pillar(-4.5, 1.0),
                pillar(4.5, 1.0),
            ],
            benches: vec![Bench {
                center: Vec3::new(1.8, 0.0, -1.5),
                size: Vec3::new(2.4, 0.5, 0.6),
                color: Vec3::new(0.45, 0.25, 0.12),
            }],
            light: Light {
                direction: Vec3::new(0.3, 1.0, 0.6),
                ambient: 0.35,
            },
            camera: Camera {
                eye: Vec3::new(0.0, 2.0, 6.0),
                look_at: Vec3::new(0.0, 1.4, -4.0),
                fov_y_deg: 55.0,
                near: 0.05,
                far: 200.0,
                roll_deg: 0.0,
            },
            vertex_budget: PAPER_VERTEX_COUNT,
            imported: None,
            mirror_absent: false,
        }
    }
}
