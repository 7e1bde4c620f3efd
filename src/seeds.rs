//! One seed per run, split into named streams (traffic, each car, planner,
//! SUMO) with a portable generator, so that adding a draw to one stream never
//! shifts another.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// FNV-1a of a stream name: a fixed, platform-independent stream number.
fn stream_number(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// The generator of stream `name` under master seed `seed`.
pub fn stream(seed: u64, name: &str) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream_number(name));
    rng
}

/// The generator of car `index`'s own stream (its thresholds).
pub fn car_stream(seed: u64, index: u32) -> ChaCha8Rng {
    stream(seed, &format!("car/{index}"))
}

/// The seed SUMO is started with (`--seed`), derived from the master seed.
pub fn sumo_seed(seed: u64) -> u32 {
    use rand::Rng;
    stream(seed, "sumo").random::<u32>() % 1_000_000_000
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: u64 = stream(7, "traffic").random();
        let b: u64 = stream(7, "traffic").random();
        let c: u64 = stream(7, "planner").random();
        let d: u64 = stream(8, "traffic").random();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_ne!(a, d);
    }
}
