//! Reading the transcript: the demonstrator's utterances with their times, in the shape the LfO
//! speech daemon writes (`transcript.json`, lfo_theory.md §6.2): three parallel lists,
//! `recognized_text`, `segment_time_start` and `segment_time_end`, times in seconds from the
//! first frame of the body recording.

use serde::Deserialize;

use lfoc_core::diag::Diagnostic;

use super::TimeRange;

/// One utterance: its text and when it was spoken.
#[derive(Clone, Debug, PartialEq)]
pub struct Utterance {
    pub text: String,
    pub time: TimeRange,
}

#[derive(Deserialize)]
struct RawTranscript {
    recognized_text: Vec<String>,
    segment_time_start: Vec<f64>,
    segment_time_end: Vec<f64>,
}

pub fn parse(text: &str) -> Result<Vec<Utterance>, Diagnostic> {
    let raw: RawTranscript =
        serde_json::from_str(text).map_err(|e| super::error::json("transcript", text, &e))?;
    let n = raw.recognized_text.len();
    if raw.segment_time_start.len() != n || raw.segment_time_end.len() != n {
        return Err(super::error::bad_value(
            "lfoc::observe::transcript-shape",
            format!(
                "the transcript's lists differ in length: {n} texts, {} start times, {} end times",
                raw.segment_time_start.len(),
                raw.segment_time_end.len()
            ),
            "`recognized_text`, `segment_time_start` and `segment_time_end` hold one entry per \
             utterance"
                .into(),
        ));
    }
    let mut out = Vec::with_capacity(n);
    for (i, text) in raw.recognized_text.into_iter().enumerate() {
        let (start, end) = (raw.segment_time_start[i], raw.segment_time_end[i]);
        if !(start.is_finite() && end.is_finite() && start >= 0.0 && end >= start) {
            return Err(super::error::bad_value(
                "lfoc::observe::transcript-shape",
                format!(
                    "utterance {} (\"{text}\") has start {start} s and end {end} s",
                    i + 1
                ),
                "times are seconds from the recording's first frame, with 0 ≤ start ≤ end".into(),
            ));
        }
        out.push(Utterance {
            text,
            time: TimeRange { start, end },
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_parallel_lists() {
        let t = parse(
            r#"{"recognized_text": ["grab the box", "pick it up"],
                "segment_time_start": [0.5, 2.0], "segment_time_end": [1.5, 2.8]}"#,
        )
        .unwrap();
        assert_eq!(t.len(), 2);
        assert_eq!(t[1].text, "pick it up");
        assert_eq!(
            t[1].time,
            TimeRange {
                start: 2.0,
                end: 2.8
            }
        );
    }

    #[test]
    fn mismatched_lists_are_reported() {
        let d = parse(
            r#"{"recognized_text": ["a"], "segment_time_start": [], "segment_time_end": [1]}"#,
        )
        .unwrap_err();
        assert!(
            d.message.contains("1 texts, 0 start times"),
            "{}",
            d.message
        );
    }
}
