//! The parallel pipeline of [`Sweep::run`]: points solved in chunks on a
//! rayon pool, matched to their predecessors, given track ids, formatted
//! and written in order, with one barrier per pass (docs/performance.md).

use super::point::{PointMode, PointResult, Scratch, Sweep, SweepError};

/// For each mode of a point, the predecessor mode it continues; `None` for
/// the first point (see [`crate::sweep::track::matches`]).
type Matches = Option<Vec<Option<usize>>>;

/// The most bytes of eigenvectors the tracker holds from earlier chunks:
/// tracking along the first axis keeps the last [`Grid::first_axis_stride`]
/// points. A grid whose stride would hold more (a 100 × 100 × 100 grid at
/// 20 coordinates per series, 57 modes a point: 0.55 GB) is tracked in
/// point order instead.
///
/// [`Grid::first_axis_stride`]: crate::sweep::Grid::first_axis_stride
pub const TRACK_WINDOW_BYTES: usize = 256 << 20;

/// The last `stride` results (or their modes) of earlier chunks, by point.
struct Window<T> {
    items: std::collections::VecDeque<(usize, T)>,
    stride: usize,
}

impl<T: Clone> Window<T> {
    fn new(stride: usize) -> Self {
        Window { items: std::collections::VecDeque::new(), stride }
    }

    /// Keep the last of `chunk`'s items (their points, in order).
    fn push<'c>(&mut self, chunk: impl DoubleEndedIterator<Item = (usize, &'c T)> + ExactSizeIterator)
    where
        T: 'c,
    {
        let keep = self.stride.min(chunk.len());
        let skip = chunk.len() - keep;
        self.items.extend(chunk.skip(skip).map(|(p, t)| (p, t.clone())));
        while self.items.len() > self.stride {
            self.items.pop_front();
        }
    }

    /// The item of point `q`, if held.
    fn get(&self, q: usize) -> Option<&T> {
        let first = self.items.front()?.0;
        self.items.get(q.checked_sub(first)?).filter(|(p, _)| *p == q).map(|(_, t)| t)
    }
}

/// Points per worker in one pass of [`Sweep::run`]'s pipeline: a chunk is
/// this many points times the thread count. Small enough that a chunk's
/// results, eigenvectors and text stay in cache and that few fresh pages
/// are touched; large enough that one barrier per pass costs little. On
/// the 20 000-point sweeps of docs/performance.md, 64 against 512-point
/// chunks: 4–9 % less time with one thread and 4–11 % with two.
pub const CHUNK_PER_WORKER: usize = 64;

/// A chunk's results with their track matches.
type Matched = (Vec<PointResult>, Vec<Matches>);

/// A chunk's results with their formatted output.
type Formatted = (Vec<PointResult>, Vec<String>);

/// Why a sweep stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Point(#[from] SweepError),
    #[error("writing output: {0}")]
    Io(#[from] std::io::Error),
    #[error("cannot start {0} threads: {1}")]
    Threads(usize, String),
}

/// Progress of a sweep: called with the number of points solved so far
/// and the total (the library draws nothing; the command line draws a bar).
pub type Progress<'p> = &'p (dyn Fn(usize, usize) + Sync);

/// How [`Sweep::run`] behaves.
#[derive(Clone, Copy)]
pub struct RunOptions<'p> {
    /// Worker threads (0: rayon's default, one per core).
    pub threads: usize,
    /// Track modes across points (else every `track` stays `None`).
    pub track: bool,
    /// Keep at most this many modes per point (lowest frequencies).
    pub count: Option<usize>,
    /// Report progress after every chunk.
    pub progress: Option<Progress<'p>>,
}

impl std::fmt::Debug for RunOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOptions")
            .field("threads", &self.threads)
            .field("track", &self.track)
            .field("count", &self.count)
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

impl<'a> Sweep<'a> {
    /// The step back a point is tracked from ([`Grid::predecessor`](crate::sweep::Grid::predecessor)):
    /// along the first axis when its window of eigenvectors fits in
    /// [`TRACK_WINDOW_BYTES`] (at most `count` modes a point), else 1.
    pub fn track_stride(&self, count: Option<usize>) -> usize {
        let n = self.model.n();
        let modes = count.unwrap_or(2 * n).min(2 * n).max(1);
        let per_point = modes * n * size_of::<faer::c64>() + 256;
        let stride = self.grid.first_axis_stride();
        if stride.saturating_mul(per_point) <= TRACK_WINDOW_BYTES {
            stride
        } else {
            1
        }
    }

    /// Solve every point in parallel, in chunks, and hand the results to
    /// `sink` in point order as soon as each chunk is done (so output can be
    /// streamed and a killed sweep leaves everything before it).
    ///
    /// A chunk goes through five stages, each a pass later than the last:
    /// solve, match (each point's modes against its predecessor's, which
    /// needs no track ids), apply (the sequential propagation of track ids),
    /// format, and write. One pass on the pool runs the stages of five
    /// chunks at once: solve chunk i, match i − 1, format i − 3 and free
    /// i − 5 in parallel, and, as one more task beside them, apply the track
    /// ids of i − 2 and write i − 4 (which is why `sink` must be `Send`).
    /// Each pass ends on a single barrier, and no core waits on tracking or
    /// output.
    ///
    /// If a point fails, nothing after it is solved, every point before it
    /// still reaches `sink` (tracked), and then its error is returned.
    pub fn run(
        &self,
        opts: RunOptions<'_>,
        format: impl Fn(&PointResult, &mut String) + Sync,
        mut sink: impl FnMut(&PointResult, &str) -> std::io::Result<()> + Send,
    ) -> Result<(), RunError> {
        use rayon::prelude::*;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(opts.threads)
            .build()
            .map_err(|e| RunError::Threads(opts.threads, e.to_string()))?;
        let total = self.grid.len();
        let dofs = self.model.dofs();
        let stride = if opts.track { self.track_stride(opts.count) } else { 1 };
        let chunk = CHUNK_PER_WORKER * pool.current_num_threads();
        let track = opts.track;
        // One scratch per worker for the whole run (rayon's map_init would
        // build one per split task).
        let scratches: Vec<std::sync::Mutex<Scratch>> = (0..pool.current_num_threads())
            .map(|_| {
                let mut s = self.scratch();
                s.keep_q = track;
                s.count = opts.count;
                std::sync::Mutex::new(s)
            })
            .collect();
        // A chunk's points up to the first that fails, and that failure.
        let solve = |start: usize, end: usize| -> (Vec<PointResult>, Option<SweepError>) {
            let all: Vec<Result<PointResult, SweepError>> = (start..end)
                .into_par_iter()
                // Small tasks: the pass ends on a barrier, and a large last
                // task would idle the other workers.
                .with_max_len(4)
                .map(|p| {
                    let i = rayon::current_thread_index().unwrap_or(0) % scratches.len();
                    let mut s = scratches[i].lock().unwrap_or_else(|e| e.into_inner());
                    let mut r = self.solve_point(p, &mut s, &dofs)?;
                    if let Some(k) = opts.count {
                        r.truncate(k);
                    }
                    Ok(r)
                })
                .collect();
            let mut ok = Vec::with_capacity(all.len());
            for r in all {
                match r {
                    Ok(r) => ok.push(r),
                    Err(e) => return (ok, Some(e)),
                }
            }
            (ok, None)
        };
        let match_chunk = |c: &[PointResult], window: &Window<PointResult>| -> Vec<Matches> {
            c.par_iter()
                .with_max_len(8)
                .map(|r| {
                    let q = self.grid.predecessor(r.point, stride)?;
                    let pm = match q.checked_sub(c[0].point) {
                        Some(i) => c.get(i),
                        None => window.get(q),
                    };
                    pm.map(|pm| crate::sweep::track::matches(pm, r))
                })
                .collect()
        };
        // Formatting also frees the eigenvectors and the matches, on the
        // workers (not on the calling thread, which would free into the
        // workers' allocator arenas).
        let format_chunk = |(mut v, found): Matched| -> Formatted {
            let (texts, ()) = rayon::join(
                || {
                    v.par_iter_mut()
                        .with_max_len(16)
                        .map(|r| {
                            // ≈ 150 bytes per CSV row: no regrowth while formatting.
                            let mut s = String::with_capacity(64 + 192 * r.modes.len());
                            format(r, &mut s);
                            r.q = Vec::new();
                            s
                        })
                        .collect()
                },
                || found.into_par_iter().with_max_len(64).for_each(drop),
            );
            (v, texts)
        };
        let mut failed: Option<SweepError> = None;
        // The whole pipeline runs on the pool, so a pass starts without
        // waking a thread from outside it (in a VM, a woken thread placed
        // beside its waker waits ≈ 0.3 ms per pass for the CPU).
        let piped = pool.install(|| -> Result<(), RunError> {
            // Pipeline state: a chunk moves one slot per pass.
            let mut solved: Option<Vec<PointResult>> = None;
            let mut matched: Option<Matched> = None;
            let mut applied: Option<Matched> = None;
            let mut formatted: Option<Formatted> = None;
            let mut written: Option<Formatted> = None;
            // Copies (with q) that the match stage needs from earlier chunks,
            // and copies (with track ids) that the apply stage needs.
            let mut match_window: Window<PointResult> = Window::new(stride);
            let mut apply_window: Window<Vec<PointMode>> = Window::new(stride);
            let mut next_id = 0usize;
            let mut start = 0;
            while start < total || solved.is_some() || matched.is_some() || applied.is_some() || formatted.is_some() {
                let end = (start + chunk).min(total);
                let to_match = solved.take();
                let to_apply = matched.take();
                let to_format = applied.take();
                let to_write = formatted.take();
                let to_free = written.take();
                let mw = &match_window;
                // The pool's share of a pass: every stage that can run in parallel.
                let parallel = || {
                    rayon::join(
                        || (start < end).then(|| solve(start, end)),
                        || {
                            rayon::join(
                                || {
                                    to_match.map(|c| {
                                        let found = if track { match_chunk(&c, mw) } else { Vec::new() };
                                        (c, found)
                                    })
                                },
                                || {
                                    rayon::join(
                                        || to_format.map(format_chunk),
                                        || {
                                            // Freed by the workers whose allocator arenas hold them.
                                            if let Some((r, t)) = to_free {
                                                r.into_par_iter().with_max_len(64).for_each(drop);
                                                t.into_par_iter().with_max_len(64).for_each(drop);
                                            }
                                        },
                                    )
                                },
                            )
                        },
                    )
                };
                // The sequential share: track ids (sequential by nature) and
                // output. It is one task beside the parallel ones, so it never
                // oversubscribes the cores, and no thread outside the pool has
                // to be woken between passes.
                let serial_part = || -> (Option<Matched>, std::io::Result<()>, Option<Formatted>) {
                    let applied = to_apply.map(|(mut c, found)| {
                        if track {
                            let first = c.first().map(|r| r.point).unwrap_or(0);
                            for (k, m) in found.iter().enumerate() {
                                let (before, rest) = c.split_at_mut(k);
                                let p = rest[0].point;
                                match m {
                                    None => crate::sweep::track::start(&mut rest[0].modes, &mut next_id),
                                    Some(m) => {
                                        let q = self.grid.predecessor(p, stride).unwrap_or(0);
                                        let pm = match q.checked_sub(first) {
                                            Some(i) => Some(before[i].modes.as_slice()),
                                            None => apply_window.get(q).map(Vec::as_slice),
                                        };
                                        crate::sweep::track::apply(pm.unwrap_or_default(), &mut rest[0].modes, m, &mut next_id);
                                    }
                                }
                            }
                            apply_window.push(c.iter().map(|r| (r.point, &r.modes)));
                        }
                        // The matches go back to the pool to be freed.
                        (c, found)
                    });
                    let mut w = Ok(());
                    if let Some((results, texts)) = &to_write {
                        for (r, t) in results.iter().zip(texts) {
                            w = sink(r, t);
                            if w.is_err() {
                                break;
                            }
                        }
                    }
                    (applied, w, to_write)
                };
                // With one thread, the two shares simply run one after the other.
                let ((new_solved, (new_matched, (new_formatted, ()))), (new_applied, w, done)) = rayon::join(parallel, serial_part);
                w?;
                written = done;
                formatted = new_formatted;
                applied = new_applied;
                if let Some((c, found)) = new_matched {
                    if track {
                        // The next match stages' predecessors from this chunk.
                        match_window.push(c.iter().map(|r| (r.point, r)));
                    }
                    matched = Some((c, found));
                }
                if let Some((ok, err)) = new_solved {
                    if let Some(report) = opts.progress {
                        report(start + ok.len(), total);
                    }
                    if !ok.is_empty() {
                        solved = Some(ok);
                    }
                    start = end;
                    if let Some(e) = err {
                        // Solve nothing more, but finish (and write) every
                        // point before the one that failed.
                        failed = Some(e);
                        start = total;
                    }
                }
            }
            Ok(())
        });
        piped?;
        match failed {
            Some(e) => Err(e.into()),
            None => Ok(()),
        }
    }
}
