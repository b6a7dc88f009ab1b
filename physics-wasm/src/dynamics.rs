//! Dynamics: the mass matrix of the rotational coordinates and the velocity-product term ∂T/∂q.
//!
//! T = ½ M |ċ|² + ½ Σ_i (m_i |v_i − ċ|² + I_i ω_i²) with v_i − ċ = Σ_k J_i[k] q̇_k, so
//!   M_qq[k][l] = Σ_i m_i J_i[k]·J_i[l] + I_i [k moves i][l moves i]      (coords × coords)
//! and Lagrange's equations in momentum form read ṗ = Q + ∂T/∂q, with
//!   ∂T/∂q_k = Σ_i m_i v_i · ∂v_i/∂q_k = Σ_i m_i v_i · J̇_i[k]
//! (J_i is a gradient, so ∂(J_i q̇)/∂q_k = J̇_i[k]). Planar links have no gyroscopic term.

use crate::kinematics::{perp, Workspace};
use crate::model::{Model, MAX_COORDS, MAX_LINKS};
use glam::DVec2;

pub type Matrix = [[f64; MAX_COORDS]; MAX_COORDS];

/// `at_sizes!([sizes], n, |n| body)`: body with n a constant when it is one of `sizes`, which the
/// compiler then unrolls; any other size runs the same body with n as given. The same operations
/// in the same order, so the same bits (bench:ab: 3 % faster for the velocity solve's LU and
/// contact rows). A macro, not a function taking a closure: through a closure the sizes were not
/// specialised.
macro_rules! at_sizes {
    ([$($size:literal),*], $n:expr, |$v:ident| $body:expr) => {
        match $n {
            $($size => { let $v = $size; $body })*
            $v => $body,
        }
    };
}
pub(crate) use at_sizes;

/// `at_rates!(n, |n| body)`: `at_sizes!` at the embedded characters' velocity-system sizes
/// (Luxo 6, the biped 9, the cat 11 rates).
macro_rules! at_rates {
    ($n:expr, |$v:ident| $body:expr) => {
        $crate::dynamics::at_sizes!([6, 9, 11], $n, |$v| $body)
    };
}
pub(crate) use at_rates;

/// `at_coords!(n, |n| body)`: `at_sizes!` at the sizes of the mass matrix, the embedded
/// characters' rotational coordinates (Luxo 4, the biped 7, the cat 9).
macro_rules! at_coords {
    ($n:expr, |$v:ident| $body:expr) => {
        $crate::dynamics::at_sizes!([4, 7, 9], $n, |$v| $body)
    };
}
pub(crate) use at_coords;

/// Mass matrix of the rotational coordinates (translation is M·I and decoupled). With the own
/// (uncorrected) Jacobians, Σ_i m_i (own_i − J_G)[k]·(own_i − J_G)[l] = Σ_i m_i own_i[k]·own_i[l]
/// − M J_G[k]·J_G[l], so each link only visits the pairs of coordinates that move it. Takes the
/// workspace's Jacobians (`own`, `jac_com`) by field, so it can fill a matrix the workspace holds.
pub fn mass_matrix(model: &Model, own: &[[DVec2; MAX_COORDS]; MAX_LINKS], jac_com: &[DVec2; MAX_COORDS], m: &mut Matrix) {
    let nc = model.coords();
    // zeroed whole: in wasm one memory.fill, where a fill per row is a call each
    *m = [[0.0; MAX_COORDS]; MAX_COORDS];
    for (i, link) in model.links.iter().enumerate() {
        let moving = &model.moving[i];
        for (a, &k) in moving.iter().enumerate() {
            let jk = own[i][k];
            for &l in &moving[..=a] {
                m[k][l] += link.mass * jk.dot(own[i][l]) + link.inertia;
            }
        }
    }
    for k in 0..nc {
        for l in 0..=k {
            if model.floating {
                m[k][l] -= model.mass * jac_com[k].dot(jac_com[l]);
            }
            m[l][k] = m[k][l];
        }
    }
}

/// ∂T/∂q for the rotational coordinates, given velocities in `ws`.
///
/// The root angle's entry is exactly zero: turning the whole body about its COM changes no speed.
/// It is set to zero rather than computed, so that angular momentum about the COM is conserved
/// to the last bit in free flight.
pub fn velocity_forces(model: &Model, ws: &Workspace, out: &mut [f64; MAX_COORDS]) {
    let nc = model.coords();
    let first = usize::from(model.floating);
    if model.floating {
        out[0] = 0.0;
    }
    for k in first..nc {
        let link_k = crate::kinematics::link_of_coord(model, k);
        // the pivot of joint k moves with its child link
        let pivot_vel = ws.point_velocity(link_k, ws.pivot[link_k]);
        let mut jdot_com = DVec2::ZERO;
        let mut sum = 0.0;
        for &i in &model.moved_by[k] {
            let jd = perp(ws.vel[i] - pivot_vel);
            let m = model.links[i].mass;
            sum += m * ws.vel[i].dot(jd);
            jdot_com += m * jd;
        }
        if model.floating {
            // the COM correction: − Σ m_i v_i · J̇_G[k] = − ċ · Σ m_i J̇_i[k]
            sum -= ws.com_vel.dot(jdot_com);
        }
        out[k] = sum;
    }
}

/// In-place Cholesky factorisation A = L Lᵀ of the leading n×n block (lower triangle kept).
/// Fails when A is not positive definite, which a mass matrix plus damping never is unless the
/// state has gone bad.
pub fn cholesky<const N: usize>(a: &mut [[f64; N]; N], n: usize) -> Result<(), String> {
    at_coords!(n, |n| cholesky_body(a, n)).map_err(|(j, d)| format!("mass matrix is not positive definite (pivot {j} = {d})"))
}

/// `cholesky` for one n, reading the lower triangle only; the failing pivot and its value.
#[inline(always)]
fn cholesky_body<const N: usize>(a: &mut [[f64; N]; N], n: usize) -> Result<(), (usize, f64)> {
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if !(d > 0.0) {
            return Err((j, d));
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in (j + 1)..n {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    Ok(())
}

/// Solves A x = b in place for a symmetric positive definite A given by its lower triangle (the
/// velocity solve without sliding rows), overwriting it with its Cholesky factor for
/// `spd_resolve`: half the work of `lu_solve`, and no pivots to search. Fails when A is not
/// positive definite, which it is not unless the state has gone bad.
pub fn spd_solve<const N: usize>(a: &mut [[f64; N]; N], n: usize, b: &mut [f64; N]) -> Result<(), String> {
    at_rates!(n, |n| {
        cholesky_body(a, n).map_err(|(j, d)| format!("the velocity matrix is not positive definite (pivot {j} = {d})"))?;
        solve_n(a, n, b);
        Ok(())
    })
}

/// Solves A x = b in place with the Cholesky factor `spd_solve` left.
pub fn spd_resolve<const N: usize>(l: &[[f64; N]; N], n: usize, b: &mut [f64; N]) {
    at_rates!(n, |n| solve_n(l, n, b));
}

/// Solves L Lᵀ x = b in place.
pub fn solve(l: &Matrix, n: usize, b: &mut [f64; MAX_COORDS]) {
    at_coords!(n, |n| solve_n(l, n, b));
}

/// Solves L Lᵀ x = b in place, for any array size.
#[inline(always)]
pub fn solve_n<const N: usize>(l: &[[f64; N]; N], n: usize, b: &mut [f64; N]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// Solves A x = b in place by LU factorisation with partial pivoting, for the unsymmetric
/// velocity solve. A is overwritten by its factors (L's multipliers below the diagonal, U on and
/// above it) and `piv` by the row exchanges, so that `lu_resolve` can solve for another right-hand
/// side. The pivot is the first row of largest magnitude, so equal inputs take equal paths. Fails
/// when A is singular, which it is not unless the state has gone bad.
pub fn lu_solve<const N: usize>(a: &mut [[f64; N]; N], n: usize, b: &mut [f64; N], piv: &mut [usize; N]) -> Result<(), String> {
    at_rates!(n, |n| lu_body(a, n, b, piv))
}

/// Solves A x = b in place with the factors and row exchanges `lu_solve` left. Every exchange
/// first: a later exchange also moved the multipliers of the columns before it, so L is stored
/// in the rows' final order.
pub fn lu_resolve<const N: usize>(lu: &[[f64; N]; N], n: usize, b: &mut [f64; N], piv: &[usize; N]) {
    at_rates!(n, |n| {
        for (j, &p) in piv.iter().enumerate().take(n) {
            b.swap(p, j);
        }
        for j in 0..n {
            for i in (j + 1)..n {
                b[i] -= lu[i][j] * b[j];
            }
        }
        back_substitute(lu, n, b);
    });
}

/// x = U⁻¹ b in place, U the upper triangle of `u`.
#[inline(always)]
fn back_substitute<const N: usize>(u: &[[f64; N]; N], n: usize, b: &mut [f64; N]) {
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= u[i][k] * b[k];
        }
        b[i] = s / u[i][i];
    }
}

/// `lu_solve` for one n; inlined into each of its cases.
#[inline(always)]
fn lu_body<const N: usize>(a: &mut [[f64; N]; N], n: usize, b: &mut [f64; N], piv: &mut [usize; N]) -> Result<(), String> {
    for j in 0..n {
        let mut p = j;
        for i in (j + 1)..n {
            if a[i][j].abs() > a[p][j].abs() {
                p = i;
            }
        }
        if !(a[p][j].abs() > 0.0) || !a[p][j].is_finite() {
            return Err(format!("the velocity matrix is singular (column {j})"));
        }
        piv[j] = p;
        if p != j {
            // the leading n entries only, in place (a whole-row swap is three copies)
            let (upper, lower) = a.split_at_mut(p);
            upper[j][..n].swap_with_slice(&mut lower[0][..n]);
            b.swap(p, j);
        }
        let d = a[j][j];
        for i in (j + 1)..n {
            let m = a[i][j] / d;
            a[i][j] = m;
            if m == 0.0 {
                continue;
            }
            for k in (j + 1)..n {
                a[i][k] -= m * a[j][k];
            }
            b[i] -= m * b[j];
        }
    }
    back_substitute(a, n, b);
    Ok(())
}
