//! [`Curve`] for [`Squad`]: the scalar evaluation, and for long runs of the recurrence
//! variants the dense kernel of `dense::squad`. It is kept apart from `squad.rs` so that the
//! kernel, which reads a squad's arcs, sits above the curve it samples and this file above
//! both: no module reaches itself through its imports.

use crate::curve::Curve;
use crate::error::Result;
#[cfg(feature = "simd")]
use crate::slerp::Variant;
use crate::slerp::{eval_arc, sample_arc};
use crate::space::{Coords, Space};
use crate::squad::Squad;
use crate::times::KeyTimes;
use std::ops::Range;

impl Curve for Squad {
    fn space(&self) -> Space {
        self.space
    }
    fn keys(&self) -> &[Coords] {
        &self.keys
    }
    fn key_times(&self) -> Option<&KeyTimes> {
        self.times.as_ref()
    }
    fn eval_segment(&self, segment: usize, h: f64) -> Result<Coords> {
        let a = eval_arc(&self.key_arcs[segment], self.variant, h);
        let b = eval_arc(&self.inner_arcs[segment], self.variant, h);
        self.outer(segment, h, &a, &b)
    }
    fn sample_range(
        &self,
        segment: usize,
        n: usize,
        range: Range<usize>,
        out: &mut Vec<Coords>,
    ) -> Result<()> {
        // long runs of the recurrence variants: the dense kernel (`dense::DenseSquad`)
        #[cfg(feature = "simd")]
        if matches!(self.variant, Variant::DeMoivre | Variant::FastDeMoivre) {
            if let Some(r) = crate::dense::squad::sample_range(self, segment, n, &range, out) {
                return r;
            }
        }
        let mut a = Vec::with_capacity(range.len());
        let mut b = Vec::with_capacity(range.len());
        sample_arc(
            &self.key_arcs[segment],
            self.variant,
            n,
            range.clone(),
            &mut a,
        );
        sample_arc(
            &self.inner_arcs[segment],
            self.variant,
            n,
            range.clone(),
            &mut b,
        );
        out.reserve(range.len());
        for ((k, pa), pb) in range.zip(&a).zip(&b) {
            out.push(self.outer(segment, k as f64 / n as f64, pa, pb)?);
        }
        Ok(())
    }
}
