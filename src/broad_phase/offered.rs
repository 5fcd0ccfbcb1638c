//! Visiting the indices a branch-free test offers, a chunk of verdicts at a time.

use std::ops::{ControlFlow, Range};

/// `visit(k)` for every `k` of `range` for which `offered(k)` holds, in ascending order,
/// until a visit breaks (its value is returned).
///
/// The verdicts of a chunk of 64 indices are gathered into a bit mask first, so no branch
/// waits on any one of them (the loads of several elements overlap, and a misprediction is
/// paid per offered index only, not per index tested). `offered` should itself be free of
/// branches: every comparison made, combined with `&`.
#[inline(always)]
pub(crate) fn for_each_offered<B>(
    range: Range<usize>,
    offered: impl Fn(usize) -> bool,
    mut visit: impl FnMut(usize) -> ControlFlow<B>,
) -> ControlFlow<B> {
    for start in range.clone().step_by(64) {
        let chunk = start..(start + 64).min(range.end);
        let mut mask = chunk.clone().fold(0_u64, |mask, k| mask | (u64::from(offered(k)) << (k - start)));
        while mask != 0 {
            if let ControlFlow::Break(b) = visit(start + mask.trailing_zeros() as usize) {
                return ControlFlow::Break(b);
            }
            mask &= mask - 1;
        }
    }
    ControlFlow::Continue(())
}

/// The mask of up to 64 verdicts given as bytes 0 or 1: bit `k` for `verdicts[k]`.
#[inline(always)]
pub(crate) fn mask_of_verdicts(verdicts: &[u8; 64]) -> u64 {
    verdicts.chunks_exact(8).enumerate().fold(0, |mask, (word, bytes)| {
        let bytes = u64::from_le_bytes(bytes.try_into().expect("eight bytes"));
        // Byte k (0 or 1) lands on bit 56 + k of the product, with no carries between them.
        mask | ((bytes.wrapping_mul(0x0102_0408_1020_4080) >> 56) << (8 * word))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visits_the_offered_indices_in_order_across_chunks_and_stops_at_a_break() {
        let offered = |k: usize| k.is_multiple_of(3) || k == 64 || k == 127;
        let mut seen = Vec::new();
        let done = for_each_offered(5..200, offered, |k| {
            seen.push(k);
            ControlFlow::<()>::Continue(())
        });
        assert_eq!(done, ControlFlow::Continue(()));
        assert_eq!(seen, (5..200).filter(|&k| offered(k)).collect::<Vec<_>>());
        let mut seen = Vec::new();
        let stopped = for_each_offered(5..200, offered, |k| {
            seen.push(k);
            if k == 127 { ControlFlow::Break(k) } else { ControlFlow::Continue(()) }
        });
        assert_eq!(stopped, ControlFlow::Break(127));
        assert_eq!(seen, (5..=127).filter(|&k| offered(k)).collect::<Vec<_>>());
        assert_eq!(for_each_offered(7..7, |_| true, |_| ControlFlow::Break(())), ControlFlow::Continue(()));
    }

    #[test]
    fn the_mask_of_verdicts_has_a_bit_for_every_byte_set() {
        let mut verdicts = [0_u8; 64];
        for k in [0, 1, 7, 8, 30, 55, 56, 63] {
            verdicts[k] = 1;
        }
        let expected = [0, 1, 7, 8, 30, 55, 56, 63].iter().fold(0_u64, |m, &k| m | (1 << k));
        assert_eq!(mask_of_verdicts(&verdicts), expected);
        assert_eq!(mask_of_verdicts(&[1; 64]), u64::MAX);
        assert_eq!(mask_of_verdicts(&[0; 64]), 0);
    }
}
