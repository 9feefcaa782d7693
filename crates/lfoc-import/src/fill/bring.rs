//! Runs of bring tasks: one derived path, its corners shared out over the run.

use super::*;

impl Walk<'_> {
    /// Fill a run of bring tasks with one derived path (module doc).
    pub(super) fn bring_run(&mut self, run: &[PlanTask], rest: &[PlanTask]) -> Vec<FilledTask> {
        let hand = run[0].hand;
        let path = self.bring_path(hand, rest);
        let make = |t: &PlanTask, value: Filled| FilledTask {
            kind: t.kind,
            step: t.step.clone(),
            folded: t.folded.clone(),
            hand: t.hand,
            slots: {
                let mut s: Vec<(String, Filled)> = t
                    .given
                    .iter()
                    .map(|(k, g)| (k.clone(), Filled::Given(g.clone())))
                    .collect();
                s.push(("points".to_owned(), value));
                s
            },
        };
        let out: Vec<FilledTask> = match path {
            Ok(points) => share(&points, run.len())
                .into_iter()
                .zip(run)
                .map(|(ps, t)| make(t, Filled::Given(Given::Points(ps))))
                .collect(),
            Err(reason) => run
                .iter()
                .map(|t| make(t, hole("points", &t.step, reason.clone())))
                .collect(),
        };
        for t in &out {
            self.advance(t);
        }
        out
    }

    fn bring_path(&self, hand: Option<Laterality>, rest: &[PlanTask]) -> Result<Vec<Vec3>, String> {
        let items = self.items.ok_or(NO_SCENE)?;
        let (object, _) = self.held(hand);
        let object = object.ok_or("nothing is held")?;
        let obj = resolve(items, &object).ok_or(format!("`{object}` is not in the scene"))?;
        let (p0, support) = self
            .objects
            .get(&object)
            .cloned()
            .ok_or(format!("`{object}` has no position"))?;
        let target = self
            .landing(hand, rest)
            .ok_or("the plan does not say where the object goes")?;
        let landing = self.landing_pose(hand, &target).ok_or(format!(
            "`{target}` has no top face with a centre to land on (a plane has no centre)"
        ))?;
        let goal = landing + Vec3::z() * CLEARANCE;
        let mut here = obj.clone();
        here.center = p0;
        // Back out toward the robot (-x) from under anything the object would hit going
        // straight up: every item over its footprint whose underside is above the object's
        // bottom (the object may already reach past an upper board's underside once lifted).
        let overhang: Vec<&Item> = items
            .iter()
            .filter(|i| i.is_solid() && i.name != object && Some(&i.name) != support.as_ref())
            .filter(|i| i.bottom() > p0.z - obj.half.z + 1e-9 && i.overlaps_xy(&here))
            .collect();
        let mut points = Vec::new();
        let mut x = p0.x;
        if let Some(min_x) = overhang
            .iter()
            .map(|i| i.center.x - i.half.x)
            .min_by(f64::total_cmp)
        {
            x = min_x - obj.half.x - MARGIN;
            points.push(Vec3::new(x, p0.y, p0.z));
        }
        let z = p0.z.max(goal.z);
        points.push(Vec3::new(x, p0.y, z));
        points.push(Vec3::new(goal.x, goal.y, z));
        points.push(goal);
        let mut deduped: Vec<Vec3> = Vec::new();
        let mut prev = p0;
        for p in points {
            if (p - prev).norm() > 1e-9 {
                deduped.push(p);
                prev = p;
            }
        }
        if deduped.is_empty() {
            deduped.push(goal);
        }
        Ok(deduped)
    }
}

/// Share the corners of a path out over `n` tasks in order, each getting at least one point:
/// with too few corners, the longest leg is split at its midpoint until there are `n`.
fn share(points: &[Vec3], n: usize) -> Vec<Vec<Vec3>> {
    let mut pts = points.to_vec();
    while pts.len() < n {
        let (i, _) = pts
            .windows(2)
            .enumerate()
            .map(|(i, w)| (i, (w[1] - w[0]).norm()))
            .fold((0, -1.0), |best, c| if c.1 > best.1 { c } else { best });
        if pts.len() < 2 {
            pts.insert(0, pts[0]);
            continue;
        }
        let mid = (pts[i] + pts[i + 1]) / 2.0;
        pts.insert(i + 1, mid);
    }
    let m = pts.len();
    (0..n)
        .map(|k| pts[k * m / n..(k + 1) * m / n].to_vec())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn corners_are_shared_in_order_and_short_paths_split() {
        let p = [Vec3::x(), Vec3::y(), Vec3::z()];
        assert_eq!(share(&p, 3), vec![vec![p[0]], vec![p[1]], vec![p[2]]]);
        assert_eq!(share(&p, 2), vec![vec![p[0]], vec![p[1], p[2]]]);
        let split = share(&[Vec3::zeros(), Vec3::x() * 2.0], 3);
        assert_eq!(
            split,
            vec![vec![Vec3::zeros()], vec![Vec3::x()], vec![Vec3::x() * 2.0]]
        );
    }
}
