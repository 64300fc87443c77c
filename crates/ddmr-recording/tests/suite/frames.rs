//! The frame times, read from the MCAP's `/tf` stamps: from the first
//! sample to the last one, strictly increasing, one every 1/rate s.

use crate::common;

use std::sync::OnceLock;

use ddmr::recording::Recording;
use proptest::prelude::*;

fn run() -> &'static common::Run {
    static RUN: OnceLock<common::Run> = OnceLock::new();
    RUN.get_or_init(common::run)
}

fn tf_stamps(bytes: &[u8]) -> Vec<u64> {
    mcap::MessageStream::new(bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == "/tf")
        .map(|m| m.log_time)
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn frames_cover_the_run_at_the_rate(rate in 0.5f64..60.0) {
        let rec = &run().record;
        let bytes = Recording::new(&run().world, rec).unwrap().with_rate(rate).unwrap().mcap_bytes().unwrap();
        let stamps = tf_stamps(&bytes);
        let ns = |t: f64| (t * 1e9).round() as u64;
        let (t0, t1) = (rec.trajectory[0].t, rec.trajectory.last().unwrap().t);
        prop_assert_eq!(stamps[0], ns(t0));
        prop_assert_eq!(*stamps.last().unwrap(), ns(t1));
        let step = 1e9 / rate;
        for w in stamps.windows(2) {
            prop_assert!(w[1] > w[0]);
            prop_assert!((w[1] - w[0]) as f64 <= step + 2.0);
        }
        // All but the last gap are one period.
        for w in stamps[..stamps.len() - 1].windows(2) {
            prop_assert!(((w[1] - w[0]) as f64 - step).abs() <= 2.0);
        }
    }
}
