//! Disjoint sets of the numbers 0..n (union–find): which of many items
//! are joined, through any chain of pairs, to which.

/// Each number's set, as a forest: a set is named by its root.
pub struct Sets {
    up: Vec<u32>,
}

impl Sets {
    /// `n` numbers, each a set of its own.
    pub fn new(n: usize) -> Sets {
        Sets {
            up: (0..n as u32).collect(),
        }
    }

    /// The root of `k`'s set, the path to it halved on the way.
    pub fn root(&mut self, mut k: u32) -> u32 {
        while self.up[k as usize] != k {
            let next = self.up[self.up[k as usize] as usize];
            self.up[k as usize] = next;
            k = next;
        }
        k
    }

    /// One set of `a`'s and `b`'s, rooted at the smaller of the two
    /// roots (so a set's root is its least number).
    pub fn join(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.root(a), self.root(b));
        if ra != rb {
            let (lo, hi) = (ra.min(rb), ra.max(rb));
            self.up[hi as usize] = lo;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Sets;

    #[test]
    fn numbers_joined_through_a_chain_share_the_least_root() {
        let mut s = Sets::new(6);
        s.join(4, 2);
        s.join(2, 5);
        s.join(1, 3);
        assert_eq!([s.root(5), s.root(4), s.root(2)], [2, 2, 2]);
        assert_eq!([s.root(3), s.root(1)], [1, 1]);
        assert_eq!(s.root(0), 0);
        s.join(3, 5);
        assert_eq!((1..6).map(|k| s.root(k)).collect::<Vec<_>>(), [1; 5]);
    }
}
