//! janus-scene's integration tests, one binary: the flow against the exact squirmer field, points
//! output, scene files and the concentration field, STL particles, surface fields.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test helpers outside #[test] functions

/// The scene-file text of the tests' particle (chi 0.2, beta -2) and source (alpha 5 at R 3): `$before`
/// (e.g. a title line), the `[particle]` table with the `$particle` lines after chi and beta (u0, Theta,
/// levels), the `[singularity]` table, a blank line, then `$outputs` (the output tables).
macro_rules! janus_scene_toml {
    ($before:literal, [$($particle:literal),* $(,)?], $outputs:literal) => {
        concat!(
            "\n",
            $before,
            "[particle]\nchi = 0.2\nbeta = -2.0\n",
            $($particle, "\n",)*
            "\n[singularity]\nalpha = 5.0\nr = 3.0\n\n",
            $outputs
        )
    };
}

/// The tests' base scene: the particle of [`janus_scene_toml`] at Theta = 0.3 pi on level-1 meshes,
/// velocities and a 9 x 7 concentration grid.
pub(crate) const BASE: &str = janus_scene_toml!(
    "title = \"t\"\n",
    [
        "u0 = 1.0",
        "theta_over_pi = 0.3",
        "mesh_level = 1",
        "stokes_level = 1"
    ],
    r#"[outputs]
velocities = true
[outputs.grid]
x = [-2.0, 2.0]
y = [-2.0, 2.0]
nx = 9
ny = 7
concentration = true
flow = false
"#
);

mod c_series;
mod flow;
mod hostile;
mod limits;
mod points;
mod scene;
mod spheroid;
mod stl;
mod surface;
