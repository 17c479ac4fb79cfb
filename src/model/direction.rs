//! Which end of the deck a vehicle enters from. Positions stay in the deck's own coordinate x
//! (left support at `mesh.start()`); only the sign of dx/dt changes.

use serde::Deserialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// enter at the left end (smallest x) and travel towards +x (the seed's setting)
    #[default]
    LeftToRight,
    /// enter at the right end and travel towards −x
    RightToLeft,
}

impl Direction {
    pub const NAMES: [&'static str; 2] = ["left-to-right", "right-to-left"];

    /// dx/dt / |v| along the deck coordinate: +1 or −1.
    pub fn sign(self) -> f64 {
        match self {
            Direction::LeftToRight => 1.0,
            Direction::RightToLeft => -1.0,
        }
    }

    /// Deck coordinate of a point `behind` metres behind the front axle once the front has
    /// travelled `s` metres from the entry end of the deck [start, end].
    pub fn position(self, start: f64, end: f64, s: f64, behind: f64) -> f64 {
        match self {
            Direction::LeftToRight => start + s - behind,
            Direction::RightToLeft => end - s + behind,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Direction::LeftToRight => Self::NAMES[0],
            Direction::RightToLeft => Self::NAMES[1],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_mirror_about_the_deck_centre() {
        let (a, b) = (2.0, 12.0);
        for (s, behind) in [(0.0, 0.0), (3.0, 1.5), (10.0, 4.0)] {
            let l = Direction::LeftToRight.position(a, b, s, behind);
            let r = Direction::RightToLeft.position(a, b, s, behind);
            assert!((l + r - (a + b)).abs() < 1e-12);
        }
        assert_eq!(Direction::RightToLeft.position(a, b, 0.0, 0.0), b);
    }
}
