//! `Memo`: a value a model derives from a few floats, kept to skip recomputing it for the same ones.

/// The last value computed from a key of `N` floats, compared by their bit patterns (so `-0.0`
/// and `0.0` are different keys, and a NaN key matches itself), so that a hit returns exactly
/// what the computation would.
///
/// Derived data, not state: a model keeps it in a field marked `#[serde(skip)]`, so it is not
/// part of FMU states, and two memos compare equal whatever they hold, so it does not enter a
/// model's equality either.
#[derive(Debug, Clone, Copy)]
pub struct Memo<const N: usize, V> {
    entry: Option<([u64; N], V)>,
}

impl<const N: usize, V> Default for Memo<N, V> {
    fn default() -> Self {
        Memo { entry: None }
    }
}

impl<const N: usize, V> PartialEq for Memo<N, V> {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl<const N: usize, V: Copy> Memo<N, V> {
    /// The value for `key`: the one kept if it was computed for these bits, else `compute()`,
    /// which is then kept.
    pub fn get_or(&mut self, key: [f64; N], compute: impl FnOnce() -> V) -> V {
        let bits = key.map(f64::to_bits);
        match self.entry {
            Some((kept, value)) if kept == bits => value,
            _ => {
                let value = compute();
                self.entry = Some((bits, value));
                value
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Memo;

    #[test]
    fn computes_once_per_key_and_compares_bits() {
        let mut memo = Memo::<2, f64>::default();
        let mut calls = 0;
        let mut get = |memo: &mut Memo<2, f64>, key: [f64; 2]| {
            memo.get_or(key, || {
                calls += 1;
                key[0] + key[1]
            })
        };
        assert_eq!(get(&mut memo, [1.0, 2.0]), 3.0);
        assert_eq!(get(&mut memo, [1.0, 2.0]), 3.0);
        assert_eq!(get(&mut memo, [-0.0, 2.0]), 2.0);
        assert_eq!(get(&mut memo, [0.0, 2.0]), 2.0);
        assert_eq!(calls, 3);
        assert!(
            Memo::<1, i32>::default()
                == Memo {
                    entry: Some(([7], 1))
                }
        );
    }
}
