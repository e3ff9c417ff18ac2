use nalgebra::Vector3;

use super::{Terrain, TerrainAttitude};
use crate::frames::EulerTrig;

/// Level ground at height 0: roll and pitch are always zero.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FlatTerrain;

impl Terrain for FlatTerrain {
    fn height(&self, _x: f64, _y: f64) -> f64 {
        0.0
    }

    fn up_normal(&self, _x: f64, _y: f64) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, -1.0)
    }

    fn is_uniform(&self) -> bool {
        true
    }

    fn attitude(&self, _x: f64, _y: f64, _psi: f64) -> TerrainAttitude {
        TerrainAttitude { phi: 0.0, theta: 0.0, ground_z: 0.0 }
    }

    fn euler_trig(&self, _x: f64, _y: f64, psi: f64) -> EulerTrig {
        EulerTrig::level(psi)
    }
}
