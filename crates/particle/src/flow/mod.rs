//! The Janus particle's flow field by the Stokes BEM full route ([`JanusFlow`]): from the Laplace
//! solution to the traction solve whose boundary-integral representation is the flow.
//!
//! The slip is Eq. 4's `u_s = -2 (b/b_e) grad_s C U0` (mesh frame; `b/b_e = 1` on the emitting cap
//! `z > -chi`, `beta` on the absorbing one). It jumps at the rim (the mobility jumps and `grad_s C` is
//! log-singular there), so it is carried per element ([`janus_bem::stokes::SlipData::PerElement`]) in
//! three phases, one file each:
//!
//! 1. [`slip`]: each cap's one-sided slip ([`crate::JanusSolution::slip_on_cap`], from the recovered
//!    gradient or the P2 interpolant's, [`crate::SlipGradient`]) L2-projected onto the P2 functions
//!    continuous within each cap and doubled on the rim: `M_K s = int_K phi_j u_s dS` on each cap `K`
//!    (the Stokes surface rule), which keeps each cap's moments and the jump at the rim.
//! 2. [`moments`]: the ten degree-2 tangent fields `(I - n n) E n`, `n x (I - n n) E n` added so that
//!    the slip has the by-parts moments `int_K grad_s C . w dS = oint C w . nu_K dl - int_K C div_s w dS`,
//!    which need `C` only (the recovered gradient's moments are off by a few per cent next to the rim:
//!    3.4 % in the stresslet `B2` at level 2).
//! 3. [`rigid`]: the full route ([`janus_bem::stokes::StokesProblem::solve_full`]), the rigid-mode
//!    slips `-(3/2) (I - n n) dU - dOmega x n` that move its `U`, `Omega` to a target (Eq. 3 of the same
//!    Laplace solution on the sphere, else the Stokes by-parts route), and the full route again.
//!
//! Unit sphere about the origin for phases 2 and 3 (the Janus Stokes mesh, or the Laplace mesh itself).
//!
//! Tested by: `crates/scene/tests/flow.rs` (`free_space_flow_matches_the_exact_squirmer_field`,
//! `rim_layers_resolve_the_near_field`: the flow against the exact squirmer of the series' slip).

pub mod moments;
pub mod rigid;
pub mod slip;

use crate::error::ParticleError;
use crate::problem::{JanusSolution, SlipGradient};
use crate::stokes_route::StokesRoute;
use janus_bem::stokes::{RigidVelocity, SlipData, StokesProblem, TractionSolution};
use janus_core::JanusParams;
use nalgebra::Vector3;

/// A slip per Stokes element at the element's own nodes (mesh frame, units of `U0`): the input of
/// [`SlipData::PerElement`].
pub type ElementSlip = Vec<[Vector3<f64>; 6]>;

/// The two full-route solves of [`JanusFlow::solve`].
#[derive(Debug, Clone)]
pub struct FlowSolution {
    /// `U`, `Omega` (mesh frame) of the first solve, before the rigid-mode correction (a diagnostic of
    /// the recovered slip near the rim).
    pub uncorrected: RigidVelocity,
    /// The solve with the corrected slip: its velocity is the target, its traction carries the flow
    /// ([`janus_bem::stokes::FlowField`]).
    pub corrected: TractionSolution,
}

/// The slip-to-flow pipeline of one Laplace solution on one Stokes route (module doc).
#[derive(Debug, Clone, Copy)]
pub struct JanusFlow<'a> {
    route: &'a StokesRoute,
    sol: &'a JanusSolution<'a>,
    params: JanusParams,
    gradient: SlipGradient,
}

impl<'a> JanusFlow<'a> {
    /// The pipeline for `sol` on `route`'s Stokes mesh with the particle `params` (its chi must be the
    /// mesh's) and the slip's `gradient` ([`SlipGradient::Interpolant`] only when the Stokes mesh is the
    /// Laplace mesh, so each element sees its own Laplace element's gradient).
    pub fn new(
        route: &'a StokesRoute,
        sol: &'a JanusSolution<'a>,
        params: JanusParams,
        gradient: SlipGradient,
    ) -> Result<Self, ParticleError> {
        let mesh_chi = sol.bem.chi();
        if params.chi() != mesh_chi || route.chi() != mesh_chi {
            return Err(ParticleError::ChiMismatch {
                params: params.chi(),
                mesh: mesh_chi,
            });
        }
        Ok(Self {
            route,
            sol,
            params,
            gradient,
        })
    }

    /// The Stokes problem the flow is solved on.
    pub fn problem(&self) -> &'a StokesProblem {
        self.route.problem()
    }

    /// Phase 1 ([`slip`]): each cap's slip, L2-projected per cap.
    pub fn projected_slip(&self) -> Result<ElementSlip, ParticleError> {
        slip::cap_projected(self.problem(), self.sol, self.params, self.gradient)
    }

    /// Phase 2 ([`moments`]): `slip` with the by-parts degree-2 moments.
    pub fn moment_corrected(
        &self,
        slip: &[[Vector3<f64>; 6]],
    ) -> Result<ElementSlip, ParticleError> {
        moments::moment_corrected(self.problem(), self.sol, self.params, slip)
    }

    /// Phases 1 and 2: the slip the full route starts from.
    pub fn rim_slip(&self) -> Result<ElementSlip, ParticleError> {
        self.moment_corrected(&self.projected_slip()?)
    }

    /// The full route on [`Self::rim_slip`], without the rigid-mode correction: an independent check of
    /// the resistance route, limited by the recovered slip's moments.
    pub fn solve_uncorrected(&self) -> Result<TractionSolution, ParticleError> {
        let es = self.rim_slip()?;
        Ok(self.problem().solve_full(&SlipData::PerElement(&es))?)
    }

    /// The rigid motion the flow carries (mesh frame, times `u0`; [`rigid::target`]).
    pub fn target(&self) -> Result<RigidVelocity, ParticleError> {
        rigid::target(self.route, self.sol, self.params)
    }

    /// The flow: [`Self::rim_slip`], the full route, the rigid-mode correction to `target`
    /// ([`Self::target`] unless the caller has another) and the full route again.
    pub fn solve(&self, target: &RigidVelocity) -> Result<FlowSolution, ParticleError> {
        let problem = self.problem();
        let es = self.rim_slip()?;
        let first = problem.solve_full(&SlipData::PerElement(&es))?;
        let slip = rigid::corrected(problem, &es, &first.velocity, target);
        let corrected = problem.solve_full(&SlipData::PerElement(&slip))?;
        Ok(FlowSolution {
            uncorrected: first.velocity,
            corrected,
        })
    }
}
