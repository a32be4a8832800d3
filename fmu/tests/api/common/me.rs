//! A SwingKnee Model Exchange instance driven as an importer drives it:
//! states, derivatives, indicators, events, directional derivatives and an
//! importer's RK4 step (shared by the Model Exchange tests).

use super::*;

/// SwingKnee's continuous states: the shank's angle and velocity, the
/// damper's deflection and hysteretic variable.
pub const NX: usize = 4;

/// A Model Exchange instance in Continuous-Time Mode.
pub struct Me(pub Fmu);

impl Me {
    /// Instantiated, `setup` applied (set values before initialization),
    /// initialized, through the first event iteration, in CT mode.
    pub fn start(setup: impl FnOnce(&Fmu)) -> Self {
        let fmu = Fmu::exchange(true);
        setup(&fmu);
        fmu.init(None);
        let me = Me(fmu);
        me.event();
        me
    }
    pub fn c(&self) -> fmi2Component {
        self.0 .0
    }
    pub fn set_time(&self, t: f64) {
        // SAFETY: live instance.
        assert_eq!(unsafe { fmi2SetTime(self.c(), t) }, OK);
    }
    pub fn set_states(&self, x: [f64; NX]) {
        // SAFETY: NX states.
        assert_eq!(
            unsafe { fmi2SetContinuousStates(self.c(), x.as_ptr(), NX) },
            OK
        );
    }
    /// The shank's angle and velocity set, the damper's states kept.
    pub fn set_shank(&self, angle: f64, velocity: f64) {
        let x = self.states();
        self.set_states([angle, velocity, x[2], x[3]]);
    }
    pub fn states(&self) -> [f64; NX] {
        let mut x = [f64::NAN; NX];
        // SAFETY: NX states.
        assert_eq!(
            unsafe { fmi2GetContinuousStates(self.c(), x.as_mut_ptr(), NX) },
            OK
        );
        x
    }
    pub fn derivatives(&self) -> [f64; NX] {
        let mut dx = [f64::NAN; NX];
        // SAFETY: NX states.
        assert_eq!(
            unsafe { fmi2GetDerivatives(self.c(), dx.as_mut_ptr(), NX) },
            OK
        );
        dx
    }
    pub fn indicator(&self) -> f64 {
        let mut z = f64::NAN;
        // SAFETY: one indicator.
        assert_eq!(unsafe { fmi2GetEventIndicators(self.c(), &mut z, 1) }, OK);
        z
    }
    /// An event: Event Mode, one fmi2NewDiscreteStates (which must end the
    /// iteration and change no state), back to CT mode.
    pub fn event(&self) {
        let mut info = fmi2EventInfo::default();
        // SAFETY: live instance, valid out-pointer.
        unsafe {
            let s = fmi2EnterEventMode(self.c());
            assert!(s == OK, "fmi2EnterEventMode: {s}");
            assert_eq!(fmi2NewDiscreteStates(self.c(), &mut info), OK);
            assert_eq!(fmi2EnterContinuousTimeMode(self.c()), OK);
        }
        assert_eq!(info.newDiscreteStatesNeeded, 0);
        assert_eq!(info.valuesOfContinuousStatesChanged, 0);
        assert_eq!(info.terminateSimulation, 0);
    }
    /// fmi2CompletedIntegratorStep: whether it asks for a step event.
    pub fn completed(&self) -> bool {
        let (mut event, mut terminate) = (7, 1);
        // SAFETY: valid out-pointers.
        let s = unsafe { fmi2CompletedIntegratorStep(self.c(), 1, &mut event, &mut terminate) };
        assert_eq!((s, terminate), (OK, 0));
        assert!(event == 0 || event == 1, "{event}");
        event == 1
    }
    /// `J seed` for the named unknowns and knowns.
    pub fn jacobian_times(&self, unknowns: &[&str], knowns: &[&str], seed: &[f64]) -> Vec<f64> {
        let u: Vec<u32> = unknowns.iter().map(|n| vr(n)).collect();
        let k: Vec<u32> = knowns.iter().map(|n| vr(n)).collect();
        let mut out = vec![f64::NAN; u.len()];
        // SAFETY: arrays of the lengths given.
        let s = unsafe {
            fmi2GetDirectionalDerivative(
                self.c(),
                u.as_ptr(),
                u.len(),
                k.as_ptr(),
                k.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        assert_eq!(s, OK, "{:?}", log_since(0));
        out
    }
    /// One classical RK4 step of the importer from `t` by `h`, written in
    /// vector form from the derivatives the FMU gives; whether the FMU asks
    /// for a step event after it.
    pub fn rk4(&self, t: f64, h: f64) -> bool {
        let x = self.states();
        let f = |t: f64, x: [f64; NX]| {
            self.set_time(t);
            self.set_states(x);
            self.derivatives()
        };
        let add = |x: [f64; NX], k: [f64; NX], s: f64| -> [f64; NX] {
            std::array::from_fn(|i| x[i] + s * k[i])
        };
        let k1 = f(t, x);
        let k2 = f(t + 0.5 * h, add(x, k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, add(x, k2, 0.5 * h));
        let k4 = f(t + h, add(x, k3, h));
        let sum = |i: usize| k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i];
        let next: [f64; NX] = std::array::from_fn(|i| x[i] + h / 6.0 * sum(i));
        self.set_time(t + h);
        self.set_states(next);
        self.completed()
    }
}
