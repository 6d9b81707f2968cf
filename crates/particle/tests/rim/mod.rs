//! The 3D mesh's own rim treatment ([`janus_particle::CapFluxSource::Rim`], `MeshSpec::rim_subtracted`)
//! against the Legendre series on the free Janus sphere: Eq. 3 velocity and surface concentration near
//! the rim, with tolerances the mesh without the subtraction misses by 10 to 100 times.

use janus_core::{JanusParams, Singularity};
use janus_particle::{
    velocity_error, CapFluxSource, Configuration, JanusBem, MeshRouteOptions, MeshSolver, MeshSpec,
    Route, VelocitySolver,
};
use janus_series::concentration::surface_field;
use janus_series::{JanusBalance, Truncation};

const FREE: Singularity = Singularity {
    alpha: 0.0,
    r: 10.0,
    theta: 0.0,
};

/// Largest error of the surface C at 0.05 from the rim on both caps.
fn rim_c_error(bem: &JanusBem, chi: f64) -> Result<f64, Box<dyn std::error::Error>> {
    let sol = bem.solve(FREE)?;
    let theta_r = (-chi).acos();
    let balance = JanusBalance::new(chi)?;
    let mut worst: f64 = 0.0;
    for d in [-0.05, 0.05] {
        let t = theta_r + d;
        let c = sol.surface_concentration(t, 0.7)?;
        let s = surface_field(balance, FREE, t, 0.7, Truncation::default())?;
        worst = worst.max((c - s.c.value).abs());
    }
    Ok(worst)
}

#[test]
fn rim_subtraction_beats_the_plain_mesh_on_the_free_sphere_without_the_meridian() {
    let chi = -0.5;
    let params = JanusParams::new(chi, 0.5, 1.0).unwrap();
    let mut spec = MeshSpec::new(2);
    spec.grading = 2.0;
    let rim = JanusBem::new(chi, &spec.clone().rim_subtracted()).unwrap();
    assert!(rim.cap_flux().is_none() && rim.rim_subtraction().is_some());
    let plain = JanusBem::new(chi, &spec.flux_on_mesh()).unwrap();
    let v_rim = rim.solve(FREE).unwrap().velocity(&params).unwrap();
    let v_plain = plain.solve(FREE).unwrap().velocity(&params).unwrap();
    let (_, e_rim) = velocity_error(&params, FREE, &v_rim).unwrap();
    let (_, e_plain) = velocity_error(&params, FREE, &v_plain).unwrap();
    // Measured: 4.2e-6 and 4.9e-4 (level 2, grading 2, 822 DOF).
    assert!(e_rim < 2e-5, "rim subtraction: {e_rim:e}");
    assert!(e_plain > 1e-4, "plain mesh: {e_plain:e}");
    // Surface C at 0.05 from the rim: measured 3.4e-4 and 6.2e-3.
    let (c_rim, c_plain) = (
        rim_c_error(&rim, chi).unwrap(),
        rim_c_error(&plain, chi).unwrap(),
    );
    assert!(c_rim < 1e-3, "rim subtraction: {c_rim:e}");
    assert!(c_plain > 3e-3, "plain mesh: {c_plain:e}");
}

#[test]
fn seam_rim_option_solves_the_free_particle_on_the_mesh_alone() {
    let chi = -0.9;
    let params = JanusParams::new(chi, 0.5, 1.0).unwrap();
    let options = MeshRouteOptions {
        level: 2,
        grading: 2.0,
        cap_flux: CapFluxSource::Rim,
        refine_near_contact: true,
    };
    let solver = MeshSolver::new(Route::Eq3, chi, options).unwrap();
    let config = Configuration::free(params, 0.0).unwrap();
    let v = solver.velocity_value(&config).unwrap();
    let (_, err) = velocity_error(&params, FREE, &v).unwrap();
    // Measured 3.4e-5 (718 DOF); the plain mesh: 3.0e-3.
    assert!(err < 1e-4, "{err:e}");
}
