//! Challenges: goals a performer can beat, as data (challenges/*.json, format in
//! challenges/README.md), judged from the simulation's own state after every step.
//!
//! The judge reads only what the Sim computes (`Reading`: link poses, the centre of mass, the
//! failure and highlight criteria) and keeps a few numbers of its own (steps seen, the root's
//! unwrapped turn, the goal's progress), so the same steps give the same verdict natively, in
//! wasm, live and in a replay: a verified result cannot be had without performing it.

use crate::model::ContactPoint;
use crate::world::World;
use crate::sim::Sim;
use serde::Deserialize;
use std::f64::consts::TAU;

include!(concat!(env!("OUT_DIR"), "/challenges.rs"));

/// A bound on a quantity: at least `ge`, at most `le` (either or both).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bound {
    pub ge: Option<f64>,
    pub le: Option<f64>,
}

impl Bound {
    fn holds(&self, x: f64) -> bool {
        self.ge.is_none_or(|g| x >= g) && self.le.is_none_or(|l| x <= l)
    }
}

/// A condition on the state now.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub enum Cond {
    /// the character's highlight criterion (upright, grounded, balanced, as its data says)
    Good(bool),
    /// centre of mass x minus where it was at the start, m
    ComDx(Bound),
    /// centre of mass height, m
    ComY(Bound),
    /// the root link's rotation since the start, unwrapped, rad (anticlockwise positive)
    Turn(Bound),
    /// every named contact point at least `ge` m above the ground
    Lifted { contacts: Vec<String>, ge: f64 },
    /// the first contact point minus the second, height, m
    Above { high: String, low: String, by: f64 },
    /// every named contact point rests on a piece of the world (a box, a step, a ramp), not the
    /// ground: within 2 mm of its surface and at least 1 cm above the ground's level
    OnPiece(Vec<String>),
    Any(Vec<Cond>),
    All(Vec<Cond>),
}

/// What has to happen, in order.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub enum Goal {
    /// the condition holds at some step
    Reach(Cond),
    /// the condition holds for `seconds` without a break
    Hold { when: Cond, seconds: f64 },
    /// `low`, then `high`, `count` times over
    Cycles { low: Cond, high: Cond, count: u32 },
    /// each goal after the one before
    Sequence(Vec<Goal>),
}

#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct ChallengeSpec {
    pub id: String,
    pub title: String,
    pub character: String,
    pub mapping: String,
    /// the attempt's time limit, simulated s
    pub seconds: f64,
    /// what to do, in the performer's words
    pub goal: String,
    pub test: Goal,
    /// for a distance goal, the finish line's distance from the start's centre of mass, m (drawn)
    pub finish: Option<f64>,
    /// the world it is performed in (`worlds/*.json`), flat if not given
    #[serde(default = "flat")]
    pub world: String,
}

fn flat() -> String {
    "flat".into()
}

/// The contact points, resolved to indices, of the conditions of one character.
#[derive(Clone, Debug)]
enum Leaf {
    Reach(Check),
    Hold { when: Check, steps: u64 },
    Cycles { low: Check, high: Check, count: u32 },
}

#[derive(Clone, Debug)]
enum Check {
    Good(bool),
    ComDx(Bound),
    ComY(Bound),
    Turn(Bound),
    Lifted(Vec<usize>, f64),
    Above(usize, usize, f64),
    OnPiece(Vec<usize>),
    Any(Vec<Check>),
    All(Vec<Check>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    Running,
    /// the goal was met at this many steps from the start
    Done(u64),
    /// the character failed (fell) at this step
    Fell(u64),
    /// the time limit passed at this step
    TimeUp(u64),
}

impl Verdict {
    /// 0 running, 1 done, 2 fell, 3 time up: the wasm boundary's code
    pub fn code(self) -> u8 {
        match self {
            Verdict::Running => 0,
            Verdict::Done(_) => 1,
            Verdict::Fell(_) => 2,
            Verdict::TimeUp(_) => 3,
        }
    }
}

pub fn challenge_ids() -> Vec<String> {
    CHALLENGES.iter().map(|(n, _)| (*n).to_string()).collect()
}

pub fn challenge_json(id: &str) -> Result<&'static str, String> {
    CHALLENGES.iter().find(|(n, _)| *n == id).map(|(_, j)| *j).ok_or_else(|| {
        format!("unknown challenge {id:?}; there are {}", challenge_ids().join(", "))
    })
}

pub fn parse_spec(json: &str) -> Result<ChallengeSpec, String> {
    let spec: ChallengeSpec = serde_json::from_str(json).map_err(|e| format!("challenge: {e}"))?;
    if !(spec.seconds.is_finite() && spec.seconds > 0.0 && spec.seconds <= 120.0) {
        return Err(format!("challenge {}: seconds must be in (0, 120], got {}", spec.id, spec.seconds));
    }
    crate::world::world_json(&spec.world).map_err(|e| format!("challenge {}: {e}", spec.id))?;
    Ok(spec)
}

/// What the judge reads of the Sim after a step.
pub struct Reading<'a> {
    /// `Sim::link_poses`: [x, y, angle] per link
    pub poses: &'a [f64],
    pub com: [f64; 2],
    pub failed: bool,
    pub good: bool,
}

impl Reading<'_> {
    pub fn of(sim: &mut Sim) -> (Vec<f64>, [f64; 2], bool, bool) {
        let c = sim.com();
        (sim.link_poses(), [c.x, c.y], sim.failed(), sim.good())
    }
}

/// One attempt at a challenge, from the state the Sim is in when it begins.
#[derive(Clone, Debug)]
pub struct Judge {
    pub spec: ChallengeSpec,
    contacts: Vec<ContactPoint>,
    /// the Sim's world, for `onPiece`
    world: std::rc::Rc<World>,
    leaves: Vec<Leaf>,
    dt: f64,
    limit: u64,
    start_com_x: f64,
    last_angle: f64,
    turn: f64,
    steps: u64,
    /// the leaf being worked on, and its progress: steps held, or cycles done and whether low was met
    stage: usize,
    held: u64,
    cycles: u32,
    low_met: bool,
    verdict: Verdict,
}

impl Judge {
    /// A judge for `spec` on `sim`'s character (its contact points and step), before the start.
    pub fn new(spec: ChallengeSpec, sim: &Sim) -> Result<Judge, String> {
        if sim.model.name != spec.character {
            return Err(format!("challenge {} is for {}, not {}", spec.id, spec.character, sim.model.name));
        }
        if sim.model.world.id != spec.world {
            return Err(format!("challenge {} is in world '{}', not '{}'", spec.id, spec.world, sim.model.world.id));
        }
        let dt = sim.dt();
        let mut leaves = Vec::new();
        flatten(&spec.test, sim, dt, &mut leaves)?;
        if leaves.is_empty() {
            return Err(format!("challenge {}: its test has no goal", spec.id));
        }
        Ok(Judge {
            limit: (spec.seconds / dt).round() as u64,
            spec,
            contacts: sim.model.contacts.clone(),
            world: std::rc::Rc::new(sim.model.world.clone()),
            leaves,
            dt,
            start_com_x: 0.0,
            last_angle: 0.0,
            turn: 0.0,
            steps: 0,
            stage: 0,
            held: 0,
            cycles: 0,
            low_met: false,
            verdict: Verdict::Running,
        })
    }

    pub fn verdict(&self) -> Verdict {
        self.verdict
    }

    /// The attempt starts from this state: where the centre of mass is, how the root is turned.
    pub fn begin(&mut self, poses: &[f64], com: [f64; 2]) -> Result<(), String> {
        if poses.len() < 3 {
            return Err(format!("challenge {}: begin needs the link poses", self.spec.id));
        }
        self.start_com_x = com[0];
        self.last_angle = poses[2];
        Ok(())
    }

    /// After every step of the attempt, the Sim's reading then. The verdict, once given, stays.
    pub fn observe(&mut self, r: &Reading) -> Result<Verdict, String> {
        if self.verdict != Verdict::Running {
            return Ok(self.verdict);
        }
        let need = 3 * self.contacts.iter().map(|c| c.link + 1).max().unwrap_or(1);
        if r.poses.len() < need.max(3) || !r.poses.iter().chain(&r.com).all(|x| x.is_finite()) {
            return Err(format!("challenge {}: a reading needs {need} finite pose numbers and a finite centre of mass", self.spec.id));
        }
        self.steps += 1;
        self.turn += libm::remainder(r.poses[2] - self.last_angle, TAU);
        self.last_angle = r.poses[2];
        if r.failed {
            self.verdict = Verdict::Fell(self.steps);
            return Ok(self.verdict);
        }
        let contacts = std::mem::take(&mut self.contacts);
        let world = std::rc::Rc::clone(&self.world);
        let met = self.advance(&View { r, contacts: &contacts, world: &world, start_com_x: self.start_com_x, turn: self.turn });
        self.contacts = contacts;
        if met {
            self.verdict = Verdict::Done(self.steps);
        } else if self.steps >= self.limit {
            self.verdict = Verdict::TimeUp(self.steps);
        }
        Ok(self.verdict)
    }

    // works on the current leaf; true once the last one is met
    fn advance(&mut self, view: &View) -> bool {
        let met = match &self.leaves[self.stage] {
            Leaf::Reach(c) => view.check(c),
            Leaf::Hold { when, steps } => {
                self.held = if view.check(when) { self.held + 1 } else { 0 };
                self.held >= *steps
            }
            Leaf::Cycles { low, high, count } => {
                if !self.low_met {
                    self.low_met = view.check(low);
                } else if view.check(high) {
                    self.low_met = false;
                    self.cycles += 1;
                }
                self.cycles >= *count
            }
        };
        if met {
            self.stage += 1;
            self.held = 0;
            self.cycles = 0;
            self.low_met = false;
        }
        self.stage == self.leaves.len()
    }

    /// Plain data for the page: the verdict, the time, the stage, and the current stage's progress.
    pub fn status_json(&self) -> String {
        let (verdict, at) = match self.verdict {
            Verdict::Running => ("running", self.steps),
            Verdict::Done(s) => ("done", s),
            Verdict::Fell(s) => ("fell", s),
            Verdict::TimeUp(s) => ("timeUp", s),
        };
        let (done, of, unit) = match self.leaves.get(self.stage) {
            Some(Leaf::Hold { steps, .. }) => (self.held as f64 * self.dt, *steps as f64 * self.dt, "s"),
            Some(Leaf::Cycles { count, .. }) => (f64::from(self.cycles), f64::from(*count), "times"),
            _ => (0.0, 0.0, ""),
        };
        serde_json::json!({
            "id": self.spec.id,
            "verdict": verdict,
            "steps": at,
            "seconds": at as f64 * self.dt,
            "limit": self.spec.seconds,
            "stage": self.stage.min(self.leaves.len()),
            "stages": self.leaves.len(),
            "progress": { "done": done, "of": of, "unit": unit },
            "turn": self.turn,
        })
        .to_string()
    }
}

struct View<'a> {
    r: &'a Reading<'a>,
    contacts: &'a [ContactPoint],
    world: &'a World,
    start_com_x: f64,
    turn: f64,
}

impl View<'_> {
    fn height(&self, c: usize) -> f64 {
        let cp = &self.contacts[c];
        let (y, a) = (self.r.poses[3 * cp.link + 1], self.r.poses[3 * cp.link + 2]);
        y + libm::sin(a) * cp.point.x + libm::cos(a) * cp.point.y
    }

    fn point(&self, c: usize) -> glam::DVec2 {
        let cp = &self.contacts[c];
        let (x, a) = (self.r.poses[3 * cp.link], self.r.poses[3 * cp.link + 2]);
        glam::DVec2::new(x + libm::cos(a) * cp.point.x - libm::sin(a) * cp.point.y, self.height(c))
    }

    fn check(&self, c: &Check) -> bool {
        match c {
            Check::Good(want) => self.r.good == *want,
            Check::ComDx(b) => b.holds(self.r.com[0] - self.start_com_x),
            Check::ComY(b) => b.holds(self.r.com[1]),
            Check::Turn(b) => b.holds(self.turn),
            Check::Lifted(cs, ge) => cs.iter().all(|&k| self.height(k) >= *ge),
            Check::Above(hi, lo, by) => self.height(*hi) - self.height(*lo) >= *by,
            Check::OnPiece(cs) => cs.iter().all(|&k| {
                let p = self.point(k);
                p.y >= 0.01 && self.world.clearance(p) <= 0.002
            }),
            Check::Any(cs) => cs.iter().any(|k| self.check(k)),
            Check::All(cs) => cs.iter().all(|k| self.check(k)),
        }
    }
}

fn flatten(goal: &Goal, sim: &Sim, dt: f64, out: &mut Vec<Leaf>) -> Result<(), String> {
    match goal {
        Goal::Reach(c) => out.push(Leaf::Reach(resolve(c, sim)?)),
        Goal::Hold { when, seconds } => {
            if !(seconds.is_finite() && *seconds > 0.0) {
                return Err(format!("hold: seconds must be > 0, got {seconds}"));
            }
            out.push(Leaf::Hold { when: resolve(when, sim)?, steps: (seconds / dt).round() as u64 });
        }
        Goal::Cycles { low, high, count } => {
            if *count == 0 {
                return Err("cycles: count must be at least 1".into());
            }
            out.push(Leaf::Cycles { low: resolve(low, sim)?, high: resolve(high, sim)?, count: *count });
        }
        Goal::Sequence(goals) => {
            for g in goals {
                flatten(g, sim, dt, out)?;
            }
        }
    }
    Ok(())
}

fn contact(sim: &Sim, name: &str) -> Result<usize, String> {
    sim.model.contacts.iter().position(|c| c.name == name).ok_or_else(|| {
        let names: Vec<&str> = sim.model.contacts.iter().map(|c| c.name.as_str()).collect();
        format!("{} has no contact point {name:?}; it has {}", sim.model.name, names.join(", "))
    })
}

fn resolve(c: &Cond, sim: &Sim) -> Result<Check, String> {
    Ok(match c {
        Cond::Good(b) => Check::Good(*b),
        Cond::ComDx(b) => Check::ComDx(b.clone()),
        Cond::ComY(b) => Check::ComY(b.clone()),
        Cond::Turn(b) => Check::Turn(b.clone()),
        Cond::Lifted { contacts, ge } => Check::Lifted(contacts.iter().map(|n| contact(sim, n)).collect::<Result<_, _>>()?, *ge),
        Cond::Above { high, low, by } => Check::Above(contact(sim, high)?, contact(sim, low)?, *by),
        Cond::OnPiece(names) => Check::OnPiece(names.iter().map(|n| contact(sim, n)).collect::<Result<_, _>>()?),
        Cond::Any(cs) => Check::Any(cs.iter().map(|k| resolve(k, sim)).collect::<Result<_, _>>()?),
        Cond::All(cs) => Check::All(cs.iter().map(|k| resolve(k, sim)).collect::<Result<_, _>>()?),
    })
}
