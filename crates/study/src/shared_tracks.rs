//! One generated track for the runs of a batch that drive over the same track.
//!
//! A run's track depends on two inputs only: its track config (kind, spectrum, seed, …) and the
//! distance the run covers, `V·T` plus the vehicle ([`ValidRun::track_length_m`]: speed,
//! duration and the wheelset spacing). Runs of a batch whose inputs are equal — the currents or
//! gains of a grid at one speed and seed, say — share one track: the first of them to start
//! generates (or reads) it, the others wait for it and reuse it, and it is dropped when the
//! last of them ends. Two runs share a track only when both inputs are equal to the bit (the
//! track config compared in its JSON form, which writes every f64 exactly), so a run gives the
//! same numbers whether it shares its track or builds its own with
//! [`vehicle::simulation::simulate_until`]. The sweeps ([`crate::sweep::outcomes`]) and the
//! comparison ([`crate::comparison`]) run their batches through it.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, PoisonError};

use vehicle::simulation::{SimulationConfig, SimulationError, ValidRun};
use vehicle::track::Track;

use crate::batch::{Timed, run_all};

/// The tracks of a batch of runs, each built once, on first use.
pub(crate) struct SharedTracks {
    /// Per run, the index of its track (`None`: the config is invalid, and its run says why).
    track_of: Vec<Option<usize>>,
    tracks: Vec<Mutex<Slot>>,
    /// How many tracks were built (generated, read or wrapped) so far: what the tests count.
    built: AtomicUsize,
}

/// One track and the runs still to use it.
struct Slot {
    track: Option<Arc<Track>>,
    users_left: usize,
}

/// The inputs a track is built from: the track config's JSON text and the length's bits.
fn track_inputs(config: &SimulationConfig) -> Option<(String, u64)> {
    let length = config.validated().and_then(|run: ValidRun<'_>| run.track_length_m()).ok()?;
    Some((serde_json::to_string(&config.track).ok()?, length.to_bits()))
}

impl SharedTracks {
    /// The tracks of `configs`: runs with equal track inputs share one.
    pub(crate) fn new(configs: &[&SimulationConfig]) -> Self {
        let mut index: BTreeMap<(String, u64), usize> = BTreeMap::new();
        let mut users: Vec<usize> = Vec::new();
        let track_of = configs
            .iter()
            .map(|config| {
                let inputs = track_inputs(config)?;
                let next = index.len();
                let k = *index.entry(inputs).or_insert(next);
                if k == users.len() {
                    users.push(0);
                }
                users[k] += 1;
                Some(k)
            })
            .collect();
        let tracks = users
            .into_iter()
            .map(|users_left| Mutex::new(Slot { track: None, users_left }))
            .collect();
        Self { track_of, tracks, built: AtomicUsize::new(0) }
    }

    /// The runs grouped by track, in the order of first use (a run without a track alone).
    fn groups(&self) -> Vec<Vec<usize>> {
        let mut groups: Vec<Vec<usize>> = Vec::new();
        let mut group_of_track: Vec<Option<usize>> = vec![None; self.tracks.len()];
        for (i, track) in self.track_of.iter().enumerate() {
            match track.map(|k| (k, group_of_track[k])) {
                Some((_, Some(g))) => groups[g].push(i),
                Some((k, None)) => {
                    group_of_track[k] = Some(groups.len());
                    groups.push(vec![i]);
                }
                None => groups.push(vec![i]),
            }
        }
        groups
    }

    /// The order to start the runs in on `threads` threads: the runs grouped by track, and the
    /// groups taken `threads` at a time, their runs dealt in turn — so the threads start on
    /// different tracks and build them side by side instead of waiting for one, and about
    /// `threads` tracks are alive at once.
    pub(crate) fn start_order(&self, threads: usize) -> Vec<usize> {
        let groups = self.groups();
        let mut order = Vec::with_capacity(self.track_of.len());
        for chunk in groups.chunks(threads.max(1)) {
            let longest = chunk.iter().map(Vec::len).max().unwrap_or(0);
            for turn in 0..longest {
                order.extend(chunk.iter().filter_map(|group| group.get(turn)));
            }
        }
        order
    }

    /// The runs dealt into `⌈n / batch_size⌉` batches (run indices) for a distributed backend,
    /// the runs of one track kept in one batch, so that each track is built once and not once
    /// in every batch its runs would otherwise fall into: each group (cut into pieces of
    /// `batch_size` runs when it is larger) goes to the batch with the fewest runs so far, so
    /// the batches differ in size by at most one piece. A group holds the suspensions or
    /// currents of one speed and seed, so every batch gets its share of the costlier runs.
    pub(crate) fn batches(&self, batch_size: usize) -> Vec<Vec<usize>> {
        let size = batch_size.max(1);
        let count = self.track_of.len().div_ceil(size);
        let mut batches: Vec<Vec<usize>> = vec![Vec::new(); count];
        for group in self.groups() {
            for piece in group.chunks(size) {
                if let Some(emptiest) = batches.iter_mut().min_by_key(|batch| batch.len()) {
                    emptiest.extend_from_slice(piece);
                }
            }
        }
        batches
    }

    /// How many distinct tracks the runs need.
    #[cfg(test)]
    pub(crate) fn distinct(&self) -> usize {
        self.tracks.len()
    }

    /// How many tracks were built so far (at most `distinct`).
    #[cfg(test)]
    pub(crate) fn built(&self) -> usize {
        self.built.load(Ordering::Relaxed)
    }

    /// Every run `i` of `configs` (the configs these tracks were made for) on up to `threads`
    /// threads ([`run_all`]), started in [`SharedTracks::start_order`], `run(i, track)` given
    /// the run's shared track; the outcomes in run order.
    pub(crate) fn run_all<R: Send>(
        &self,
        configs: &[&SimulationConfig],
        threads: usize,
        stop: &(dyn Fn() -> bool + Sync),
        run: impl Fn(usize, &Track) -> Result<R, SimulationError> + Sync,
    ) -> Vec<Result<Timed<R>, SimulationError>> {
        let order = self.start_order(threads);
        let started = run_all(order.len(), threads, stop, |j| {
            self.on_track(order[j], configs[order[j]], &run)
        });
        let mut outcomes: Vec<Option<Result<Timed<R>, SimulationError>>> =
            (0..configs.len()).map(|_| None).collect();
        for (i, outcome) in order.into_iter().zip(started) {
            outcomes[i] = Some(outcome);
        }
        outcomes.into_iter().flatten().collect()
    }

    /// `run(i, track)` on run `i`'s shared track (config `config`), built if no run has built
    /// it yet; a run without a shared track (an invalid config) builds its own, or says why not.
    fn on_track<R>(
        &self,
        i: usize,
        config: &SimulationConfig,
        run: impl Fn(usize, &Track) -> Result<R, SimulationError>,
    ) -> Result<R, SimulationError> {
        let Some(k) = self.track_of[i] else {
            return run(i, &config.validated()?.track()?);
        };
        let track = self.acquire(k, config);
        let result = track.and_then(|track| run(i, &track));
        self.release(k);
        result
    }

    /// Track `k`, built from `config` if no run has built it yet.
    fn acquire(&self, k: usize, config: &SimulationConfig) -> Result<Arc<Track>, SimulationError> {
        let mut slot = self.tracks[k].lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(track) = &slot.track {
            return Ok(Arc::clone(track));
        }
        let track = Arc::new(config.validated()?.track()?);
        self.built.fetch_add(1, Ordering::Relaxed);
        slot.track = Some(Arc::clone(&track));
        Ok(track)
    }

    /// One run of track `k` has ended: the last one drops the track.
    fn release(&self, k: usize) {
        let mut slot = self.tracks[k].lock().unwrap_or_else(PoisonError::into_inner);
        slot.users_left = slot.users_left.saturating_sub(1);
        if slot.users_left == 0 {
            slot.track = None;
        }
    }
}
