//! One fixed step, as a table of contents of its stages, in a fixed order:
//!   derive (positions → Jacobians → mass matrix → q̇ = M⁻¹p → velocities)
//!   → ∂T/∂q → gravity → PD and joint limits → contact rows
//!   → the kick's system → active-set velocity solve → settle the contact forces → kick and drift
//!   → check (finite, within BOUND).
//! Each stage reads the model and the state only, so two equal states give equal next steps.

use crate::dynamics::{cholesky, mass_matrix, solve as cholesky_solve, velocity_forces, Matrix};
use crate::forces::{ContactRows, Forces, MAX_ROWS};
use crate::kinematics::{jacobians, positions, velocities, Workspace};
use crate::model::{Model, MAX_COORDS};
use crate::snapshot::BOUND;
use crate::state::State;
use crate::{integrate, solve};
use glam::DVec2;

/// Stages shared by the step and by read-outs that need velocities (energy, momentum).
pub struct Derived {
    pub mass: Matrix,
}

/// positions → Jacobians → mass matrix → velocities q̇ = M⁻¹ p.
pub fn derive(model: &Model, s: &State, ws: &mut Workspace) -> Result<Derived, String> {
    positions(model, s, ws);
    jacobians(model, ws);
    let mut mass: Matrix = [[0.0; MAX_COORDS]; MAX_COORDS];
    mass_matrix(model, ws, &mut mass);
    let nc = model.coords();
    let mut l = mass;
    cholesky(&mut l, nc)?;
    let mut qd = s.p;
    cholesky_solve(&l, nc, &mut qd);
    ws.qd = qd;
    ws.com_vel = if model.floating { DVec2::new(s.com_momentum[0], s.com_momentum[1]) / model.mass } else { DVec2::ZERO };
    velocities(model, ws);
    Ok(Derived { mass })
}

/// Gravity's generalised force on the rotational coordinates. Zero for a floating body (gravity
/// acts on its COM alone), the pendulum's restoring torque for a fixed root.
pub fn gravity(model: &Model, s: &State, ws: &Workspace, f: &mut Forces) {
    if model.floating {
        return;
    }
    let g = DVec2::new(s.gravity[0], s.gravity[1]);
    for k in 0..model.coords() {
        let mut sum = 0.0;
        for &i in &model.moved_by[k] {
            sum += model.links[i].mass * ws.own[i][k].dot(g);
        }
        f.q[k] += sum;
    }
}

/// Advances `s` by one step. On error (a singular solve, a non-finite or exploding value) `s`
/// is left exactly as it was.
pub fn step(model: &Model, s: &mut State, ws: &mut Workspace, rows: &mut ContactRows) -> Result<(), String> {
    let mut next = s.clone();
    let d = derive(model, &next, ws).map_err(|e| blown(model, s, &e))?;
    let mut dtdq = [0.0; MAX_COORDS];
    velocity_forces(model, ws, &mut dtdq);
    let mut f = Forces::zero();
    gravity(model, &next, ws, &mut f);
    crate::pd::actuators(model, &next, &mut f);
    crate::contact::ground(model, &mut next, ws, &mut f, rows);
    let kick = integrate::system(model, &next, &d.mass, &dtdq, &f);
    let (rates, set) = solve::rates(model, &f, rows, &kick.a, &kick.rhs).map_err(|e| blown(model, s, &e))?;
    let mut contact = [0.0; MAX_ROWS];
    solve::settle(model, &mut next, ws, &f, rows, &rates, &set.mode, &mut contact);
    integrate::kick_drift(model, &mut next, &kick, &f, rows, &rates, &set.drive, &contact);
    check(model, &next).map_err(|e| blown(model, s, &e))?;
    *s = next;
    Ok(())
}

fn blown(model: &Model, s: &State, why: &str) -> String {
    format!("simulation blew up in step {} (t = {:.4} s) of '{}': {why}; the last good state is kept", s.step + 1, s.time(model), model.name)
}

/// Every value finite and within BOUND.
fn check(model: &Model, s: &State) -> Result<(), String> {
    let nc = model.coords();
    let ok = |x: f64| x.is_finite() && x.abs() <= BOUND;
    let all = s.com.iter().chain(&s.com_momentum).chain(&s.q[..nc]).chain(&s.p[..nc]).chain(&s.anchors[..model.contacts.len()]);
    for &x in all {
        if !ok(x) {
            return Err(format!("a state value became {x}"));
        }
    }
    Ok(())
}
