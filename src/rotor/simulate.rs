//! A rotor's time response: the whole rotor's Eq. (7) by the blade's
//! integrator ([`crate::response::alpha`]), with an anisotropic support's
//! periodic terms in the hub's rows at every step (docs/rotor.md, "Time
//! response").
//!
//! The rotor's system ([`Rotor::system`], or the averaged one of a
//! periodic rotor) is integrated as a blade's is: the same step, the same
//! consistent start, the same residual checks and history. A periodic
//! rotor's terms P(2Ωt)[…] change the step matrix in two rows; the stepper
//! solves that rank-2 change by the Woodbury identity
//! ([`crate::response::Stepper`]'s module docs), so a step of a periodic
//! rotor costs what a constant one does. The blades' loads are constant
//! (each blade's f̃ and r, as [`Rotor::system`] holds them): a rotor whose
//! blade loads or conditions depend on t, or whose conditions are
//! nonlinear, is refused ([`RotorError::Simulate`]).

use super::{Rotor, RotorError};
use crate::response::{self, Alpha, Forcing, Probe, SimulateOptions, Stepper, TimeHistory};

impl Rotor {
    /// The rotor's time response from the start `opts` gives (a mode
    /// index into [`Rotor::solve`]'s modes, a state over [`Rotor::dofs`],
    /// or rest), with `probes` from [`Probe::on_rotor`].
    pub fn simulate(&self, probes: &[Probe], opts: &SimulateOptions) -> Result<TimeHistory, RotorError> {
        let set = &self.blade.set;
        if set.uses_time() {
            return Err(RotorError::Simulate {
                why: "the blade's loads or conditions depend on t; a rotor's time response takes constant loads so far".into(),
            });
        }
        if !set.nonlinear().is_empty() {
            return Err(RotorError::Simulate {
                why: "the blade's conditions are nonlinear; a rotor's time response takes linear ones".into(),
            });
        }
        let (sys, periodic) = self.assemble()?;
        let sys = sys.folded();
        let (h, steps) = response::run_length(opts, sys.n(), sys.n_lambda(), probes.len())?;
        let alpha = Alpha::new(opts.rho_inf);
        let omega = sys.omega;
        let stepper = match periodic {
            Some(part) => Stepper::with_periodic(&sys, h, alpha, part, omega),
            None => Stepper::new(&sys, h, alpha),
        }
        .map_err(response::ResponseError::Step)?;
        let frozen = periodic.map(|p| (p.at, p.blocks(0.0, omega)));
        let solve = || self.solve().map_err(|e| e.to_string());
        Ok(response::run(&sys, frozen, &solve, &Forcing::constant(&sys), stepper, probes, opts, steps)?)
    }
}
