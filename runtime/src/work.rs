//! Each muscle's work over a run: the running integral of its `power` output (force
//! times shortening rate, the power it delivers to the skeleton), by the trapezoidal
//! rule over the samples as they are written (an error of order `dt^2` per unit time;
//! exact for a power linear in time between samples).  The CSV of a model's run gets
//! one `work` column per muscle after the model's outputs.

/// The running work of the muscles whose power outputs a model has.
#[derive(Clone, Debug)]
pub struct Work {
    /// the power outputs' indices among the model's outputs
    power: Vec<usize>,
    names: Vec<String>,
    /// the last sample's time (`None` before the first) and powers
    last_t: Option<f64>,
    last_power: Vec<f64>,
    total: Vec<f64>,
}

impl Work {
    /// The work of each muscle in `muscles`, from the model's `outputs` (`power`
    /// for a model's only muscle, else `NAME_power`), named `work` / `NAME_work`.
    pub fn new(muscles: &[String], outputs: &[String]) -> Self {
        let prefixed = muscles.len() > 1;
        let (mut power, mut names) = (Vec::new(), Vec::new());
        for m in muscles {
            let prefix = if prefixed {
                format!("{m}_")
            } else {
                String::new()
            };
            if let Some(i) = outputs.iter().position(|o| *o == format!("{prefix}power")) {
                power.push(i);
                names.push(format!("{prefix}work"));
            }
        }
        let n = power.len();
        Work {
            power,
            names,
            last_t: None,
            last_power: vec![0.0; n],
            total: vec![0.0; n],
        }
    }

    /// The columns' names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The work from the first sample to the sample at `t` whose model outputs are
    /// `outputs`, into `out` (one per muscle).  Samples come in time order.
    pub fn next(&mut self, t: f64, outputs: &[f64], out: &mut [f64]) {
        for ((w, last), &i) in self
            .total
            .iter_mut()
            .zip(&mut self.last_power)
            .zip(&self.power)
        {
            if let Some(t0) = self.last_t {
                *w += 0.5 * (*last + outputs[i]) * (t - t0);
            }
            *last = outputs[i];
        }
        out.copy_from_slice(&self.total);
        self.last_t = Some(t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_work_of_a_linear_power_is_exact_and_named_by_muscle() {
        let outs: Vec<String> = ["a_F", "a_power", "b_power", "x"]
            .map(String::from)
            .to_vec();
        let mut w = Work::new(&["a".to_string(), "b".to_string()], &outs);
        assert_eq!(w.names(), ["a_work", "b_work"]);
        let mut out = [0.0; 2];
        // powers 2 t and -1: works t^2 and -t
        for k in 0..=10 {
            let t = 0.1 * k as f64;
            w.next(t, &[0.0, 2.0 * t, -1.0, 5.0], &mut out);
            assert!(
                (out[0] - t * t).abs() < 1e-15 && (out[1] + t).abs() < 1e-15,
                "{t}: {out:?}"
            );
        }
        let one = Work::new(&["m".to_string()], &["power".to_string()]);
        assert_eq!(one.names(), ["work"]);
        assert!(Work::new(&[], &outs).names().is_empty());
    }
}
