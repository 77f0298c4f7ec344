//! The log readers and writers (docs/physics.md §12): round trips of arbitrary samples, and
//! every kind of bad input refused with its type and its line or byte offset.
#![allow(missing_docs, clippy::unwrap_used)]

use std::io::Cursor;

use proptest::prelude::*;
use rins_core::sensors::{ImuSample, ImuStatus};
use rins_sim::log::bin::{BinWriter, RECORD_BYTES};
use rins_sim::log::csv::CsvWriter;
use rins_sim::log::psins::{PsinsScales, PsinsWriter};
use rins_sim::log::{
    open_reader, LogError, LogErrorKind, LogHeader, LogReader, LogRecord, LogWriter, Place,
};

fn header() -> LogHeader {
    let mut h = LogHeader::fixed(100.0, 39.9461, 140.0, 12.5);
    h.table_axis_b = Some([0.0, 0.0, 1.0]);
    h.attitude_deg = [1.0, -2.0, 37.0];
    h
}

fn record(k: u32) -> LogRecord {
    let x = f64::from(k);
    LogRecord {
        t_s: 0.01 * (x + 1.0),
        sample: ImuSample {
            dtheta_rad: [1e-7 * x, -2e-7, 3.5e-6],
            dvel_m_per_s: [1e-5, 2e-5 * x, 0.098],
            dt_s: 0.01,
            seq: k,
            status: ImuStatus::OK,
        },
        table_angle_rad: 0.001 * x,
    }
}

fn write_with(w: &mut dyn LogWriter, records: &[LogRecord]) {
    for r in records {
        w.write_record(r).unwrap();
    }
    w.finish().unwrap();
}

fn csv_bytes(records: &[LogRecord]) -> Vec<u8> {
    let mut out = Vec::new();
    write_with(&mut CsvWriter::new(&mut out, &header()).unwrap(), records);
    out
}

fn bin_bytes(records: &[LogRecord]) -> Vec<u8> {
    let mut out = Vec::new();
    write_with(&mut BinWriter::new(&mut out, &header()).unwrap(), records);
    out
}

fn psins_bytes(records: &[LogRecord], dither: bool) -> Vec<u8> {
    let mut out = Vec::new();
    let mut h = header();
    h.table_axis_b = None;
    write_with(
        &mut PsinsWriter::new(&mut out, &h, PsinsScales::default(), dither).unwrap(),
        records,
    );
    out
}

fn read_all(bytes: Vec<u8>) -> (Box<dyn LogReader>, Vec<Result<LogRecord, LogError>>) {
    let mut r = open_reader(Cursor::new(bytes)).unwrap();
    let mut v = Vec::new();
    while let Some(x) = r.next_record() {
        v.push(x);
    }
    (r, v)
}

fn open_err(bytes: Vec<u8>) -> LogError {
    match open_reader(Cursor::new(bytes)) {
        Ok(_) => panic!("opened"),
        Err(e) => e,
    }
}

fn arb_record() -> impl Strategy<Value = LogRecord> {
    let f = prop::num::f64::NORMAL | prop::num::f64::ZERO | prop::num::f64::SUBNORMAL;
    (
        prop::array::uniform3(f),
        prop::array::uniform3(f),
        1e-4..1.0f64,
        f,
        any::<u32>(),
        any::<u16>(),
    )
        .prop_map(|(th, dv, dt, angle, seq, status)| LogRecord {
            t_s: 0.0,
            sample: ImuSample {
                dtheta_rad: th,
                dvel_m_per_s: dv,
                dt_s: dt,
                seq,
                status: ImuStatus(status),
            },
            table_angle_rad: angle,
        })
}

/// Records with increasing times (the readers refuse time going back).
fn timed(mut v: Vec<LogRecord>) -> Vec<LogRecord> {
    let mut t = 0.0;
    for r in &mut v {
        t += r.sample.dt_s;
        r.t_s = t;
    }
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any finite samples, in either rins format, read back bit for bit.
    #[test]
    fn rins_formats_round_trip(v in prop::collection::vec(arb_record(), 0..40)) {
        let v = timed(v);
        for bytes in [csv_bytes(&v), bin_bytes(&v)] {
            let (r, got) = read_all(bytes);
            prop_assert_eq!(r.header(), &header());
            let got: Vec<LogRecord> = got.into_iter().map(Result::unwrap).collect();
            prop_assert_eq!(got.len(), v.len());
            for (a, b) in got.iter().zip(&v) {
                // Bit for bit, −0 and all.
                prop_assert_eq!(a.t_s.to_bits(), b.t_s.to_bits());
                prop_assert_eq!(a.table_angle_rad.to_bits(), b.table_angle_rad.to_bits());
                for i in 0..3 {
                    prop_assert_eq!(a.sample.dtheta_rad[i].to_bits(), b.sample.dtheta_rad[i].to_bits());
                    prop_assert_eq!(a.sample.dvel_m_per_s[i].to_bits(), b.sample.dvel_m_per_s[i].to_bits());
                }
                prop_assert_eq!(a.sample.dt_s.to_bits(), b.sample.dt_s.to_bits());
                prop_assert_eq!(a.sample.seq, b.sample.seq);
                prop_assert_eq!(a.sample.status, b.sample.status);
            }
        }
    }

    /// PSINS counts: every partial sum of the read increments is within ½ count of the
    /// written one (the cumulative sum is what is quantised), the times come back through the
    /// dither column to ½ µs and the periods to 1 µs, and the samples are numbered from 1.
    #[test]
    fn psins_counts_carry_their_remainders(
        v in prop::collection::vec(
            (prop::array::uniform3(-1e-3..1e-3f64), prop::array::uniform3(-0.2..0.2f64), -200i32..200),
            1..60,
        ),
        dither in any::<bool>(),
    ) {
        let records: Vec<LogRecord> = v
            .iter()
            .enumerate()
            .map(|(k, (th, dv, jitter_us))| LogRecord {
                t_s: 0.0,
                sample: ImuSample {
                    dtheta_rad: *th,
                    dvel_m_per_s: *dv,
                    dt_s: if dither { 0.01 + f64::from(*jitter_us) * 1e-6 } else { 0.01 },
                    seq: k as u32 + 7,
                    status: ImuStatus::OK,
                },
                table_angle_rad: 0.0,
            })
            .collect();
        let records = timed(records);
        let (r, got) = read_all(psins_bytes(&records, dither));
        prop_assert_eq!(r.header().attitude_deg, [1.0, -2.0, 37.0]);
        let lsb = PsinsScales::default().si(rins_sim::log::psins::G0);
        let mut sum_in = [0.0f64; 6];
        let mut sum_out = [0.0f64; 6];
        for (k, (a, b)) in got.iter().map(|x| x.as_ref().unwrap()).zip(&records).enumerate() {
            for i in 0..3 {
                sum_in[i] += b.sample.dtheta_rad[i];
                sum_out[i] += a.sample.dtheta_rad[i];
                sum_in[i + 3] += b.sample.dvel_m_per_s[i];
                sum_out[i + 3] += a.sample.dvel_m_per_s[i];
            }
            for i in 0..6 {
                // ½ count, plus the f64 rounding of the sums (1e-9 of a count here).
                prop_assert!((sum_in[i] - sum_out[i]).abs() <= lsb[i] * (0.5 + 1e-6), "column {} sample {}", i, k);
            }
            // The time to the nearest µs: the period to 1 µs.
            prop_assert!((a.sample.dt_s - b.sample.dt_s).abs() <= 1e-6 + 1e-12);
            prop_assert!((a.t_s - b.t_s).abs() <= 0.5e-6 + 1e-12);
            prop_assert_eq!(a.sample.seq, k as u32 + 1);
        }
        prop_assert_eq!(got.len(), records.len());
    }

    /// No input makes a reader panic or yield a non-finite value.
    #[test]
    fn readers_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400), which in 0..3u8) {
        let mut b = match which {
            0 => b"# rins-imu-log v1\n# imu_rate_hz = 100.0\n# lat_deg = 1.0\n# lon_deg = 2.0\nt_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_m_per_s,dvel_y_m_per_s,dvel_z_m_per_s,table_angle_rad,seq,status\n".to_vec(),
            1 => bin_bytes(&[]),
            _ => psins_bytes(&[], false),
        };
        b.extend_from_slice(&bytes);
        if let Ok(mut r) = open_reader(Cursor::new(b)) {
            while let Some(x) = r.next_record() {
                if let Ok(x) = x {
                    prop_assert!(x.t_s.is_finite() && x.sample.dt_s > 0.0);
                    prop_assert!(x.sample.dtheta_rad.iter().chain(&x.sample.dvel_m_per_s).all(|v| v.is_finite()));
                }
            }
        }
    }
}

fn csv_text() -> String {
    String::from_utf8(csv_bytes(&[record(0), record(1), record(2)])).unwrap()
}

/// The line of the first data record of `csv_text()`.
fn first_data_line() -> u64 {
    csv_text()
        .lines()
        .position(|l| l.starts_with("0.01,"))
        .unwrap() as u64
        + 1
}

fn kinds(bytes: Vec<u8>) -> Vec<Result<LogRecord, (Place, LogErrorKind)>> {
    read_all(bytes)
        .1
        .into_iter()
        .map(|r| r.map_err(|e| (e.at, e.kind)))
        .collect()
}

#[test]
fn csv_bad_records_are_typed_with_their_line() {
    let l = first_data_line();
    let text = csv_text();
    let lines: Vec<&str> = text.lines().collect();
    let with = |i: usize, new: &str| {
        let mut v: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        v[i] = new.to_string();
        (v.join("\n") + "\n").into_bytes()
    };
    let i = (l - 1) as usize;
    // Non-numeric.
    let bad = lines[i].replacen("0.01,0.01", "0.01,abc", 1);
    let got = kinds(with(i, &bad));
    assert!(
        matches!(&got[0], Err((Place::Line(n), LogErrorKind::NotNumber { column: "dt_s", .. })) if *n == l),
        "{got:?}"
    );
    assert!(got[1].is_ok() && got[2].is_ok(), "the reader goes on");
    // NaN.
    let got = kinds(with(i + 1, &lines[i + 1].replacen("0.02,", "NaN,", 1)));
    assert!(
        matches!(&got[1], Err((Place::Line(n), LogErrorKind::NotFinite { column: "t_s" })) if *n == l + 1),
        "{got:?}"
    );
    // A wrong column count.
    let got = kinds(with(i, "0.01,0.01,1,2,3"));
    assert!(
        matches!(
            &got[0],
            Err((
                _,
                LogErrorKind::Columns {
                    expected: 11,
                    found: 5
                }
            ))
        ),
        "{got:?}"
    );
    // Time going back.
    let got = kinds(with(i + 2, &lines[i + 2].replacen("0.03", "0.005", 1)));
    assert!(
        matches!(&got[2], Err((_, LogErrorKind::TimeBackwards { .. }))),
        "{got:?}"
    );
    // A period that is not positive.
    let got = kinds(with(i, &lines[i].replacen("0.01,0.01", "0.01,-0.01", 1)));
    assert!(
        matches!(&got[0], Err((_, LogErrorKind::BadPeriod { .. }))),
        "{got:?}"
    );
    // Truncated mid-line: the last record has too few columns.
    let mut cut = text.clone().into_bytes();
    cut.truncate(cut.len() - 20);
    let got = kinds(cut);
    assert!(
        matches!(got.last(), Some(Err((_, LogErrorKind::Columns { .. })))),
        "{got:?}"
    );
}

#[test]
fn csv_bad_headers_are_refused_with_line_and_key() {
    let text = csv_text();
    // No header at all.
    let e = open_err(b"t_s,dt_s\n0.01,0.01\n".to_vec());
    assert_eq!(e.kind, LogErrorKind::UnknownFormat);
    // A wrong value: the key and its line.
    let bad = text.replace("# imu_rate_hz = 100.0", "# imu_rate_hz = -5.0");
    let e = open_err(bad.into_bytes());
    assert!(
        matches!(&e.kind, LogErrorKind::Header { key, .. } if key == "imu_rate_hz"),
        "{e}"
    );
    // A missing key: named.
    let bad: String = text
        .lines()
        .filter(|l| !l.starts_with("# lat_deg"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = open_err(bad.into_bytes());
    assert!(e.to_string().contains("lat_deg"), "{e}");
    // An unknown key: its line.
    let bad = text.replace("# t0_s = 0.0", "# t0_s = 0.0\n# sample_rate = 3");
    let e = open_err(bad.clone().into_bytes());
    let line = bad.lines().position(|l| l.contains("sample_rate")).unwrap() as u64 + 1;
    assert_eq!(e.at, Place::Line(line), "{e}");
    assert!(e.to_string().contains("sample_rate"), "{e}");
    // The header ends with the file.
    let e = open_err(
        text.lines()
            .take(4)
            .collect::<Vec<_>>()
            .join("\n")
            .into_bytes(),
    );
    assert!(matches!(e.kind, LogErrorKind::MissingHeader(_)), "{e}");
    // The wrong columns.
    let e = open_err(text.replace(",seq,status", ",status,seq").into_bytes());
    assert!(
        matches!(&e.kind, LogErrorKind::Header { key, .. } if key == "columns"),
        "{e}"
    );
    // A frame the loop does not use.
    let e = open_err(
        text.replace("# body_frame = \"RFU\"", "# body_frame = \"FRD\"")
            .into_bytes(),
    );
    assert!(
        matches!(&e.kind, LogErrorKind::Header { key, .. } if key == "body_frame"),
        "{e}"
    );
}

#[test]
fn binary_bad_input_is_typed_with_its_offset() {
    let bytes = bin_bytes(&[record(0), record(1), record(2)]);
    let data_start = bytes.len() - 3 * RECORD_BYTES;
    // Truncated inside the last record.
    let mut cut = bytes.clone();
    cut.truncate(cut.len() - 10);
    let got = kinds(cut);
    assert_eq!(got.len(), 3);
    let at = (data_start + 2 * RECORD_BYTES) as u64;
    assert_eq!(
        got[2],
        Err((
            Place::Offset(at),
            LogErrorKind::Truncated {
                bytes: RECORD_BYTES - 10,
                expected: RECORD_BYTES
            }
        ))
    );
    // A NaN in the second record's Δθ_y.
    let mut nan = bytes.clone();
    let o = data_start + RECORD_BYTES + 8 * 3;
    nan[o..o + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    let got = kinds(nan);
    assert_eq!(
        got[1],
        Err((
            Place::Offset((data_start + RECORD_BYTES) as u64),
            LogErrorKind::NotFinite {
                column: "dtheta_y_rad"
            }
        ))
    );
    assert!(got[2].is_ok());
    // Truncated inside the header, and a header length beyond the file.
    let e = open_err(bytes[..20].to_vec());
    assert!(matches!(e.kind, LogErrorKind::MissingHeader(_)), "{e}");
    let mut long = bytes.clone();
    long[8..12].copy_from_slice(&u32::MAX.to_le_bytes());
    assert!(matches!(open_err(long).kind, LogErrorKind::Header { .. }));
    // A wrong header value: the key named.
    let text = String::from_utf8_lossy(&bytes[12..data_start])
        .replace("lat_deg = 39.9461", "lat_deg = 99.0");
    let mut wrong = b"RINSLOG1".to_vec();
    wrong.extend_from_slice(&(text.len() as u32).to_le_bytes());
    wrong.extend_from_slice(text.as_bytes());
    let e = open_err(wrong);
    assert!(
        matches!(&e.kind, LogErrorKind::Header { key, .. } if key == "lat_deg"),
        "{e}"
    );
}

#[test]
fn psins_bad_input_is_typed_with_its_line() {
    let text = String::from_utf8(psins_bytes(&[record(0), record(1), record(2)], false)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let first = lines.iter().rposition(|l| l.is_empty()).unwrap() + 1; // first count line
    let with = |i: usize, new: &str| {
        let mut v: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        v[i] = new.to_string();
        (v.join("\n") + "\n").into_bytes()
    };
    let got = kinds(with(first, "1 2 x 4 5 6"));
    assert!(
        matches!(&got[0], Err((Place::Line(n), LogErrorKind::NotNumber { column: "gz", .. })) if *n == first as u64 + 1),
        "{got:?}"
    );
    assert!(got[1].is_ok());
    let got = kinds(with(first + 1, "1 2 3 4 5"));
    assert!(
        matches!(
            &got[1],
            Err((
                _,
                LogErrorKind::Columns {
                    expected: 6,
                    found: 5
                }
            ))
        ),
        "{got:?}"
    );
    let got = kinds(with(first + 1, "1.5 2 3 4 5 6"));
    assert!(
        matches!(
            &got[1],
            Err((_, LogErrorKind::NotNumber { column: "gx", .. }))
        ),
        "{got:?}"
    );
    // Not a PSINS file; a header line missing; a bad interval.
    let e = open_err(text.replacen("PSINS", "PSYNS", 1).into_bytes());
    assert_eq!(e.kind, LogErrorKind::UnknownFormat);
    let e = open_err(lines[..first - 3].join("\n").into_bytes());
    assert!(matches!(e.kind, LogErrorKind::MissingHeader(_)), "{e}");
    let l2 = lines.iter().position(|l| l.starts_with("39.946")).unwrap();
    let bad = with(l2, "39.9461 140.0 0.0 0.0 0.0 9.78");
    assert!(
        matches!(&open_err(bad).kind, LogErrorKind::Header { key, .. } if key.contains("interval"))
    );
    let bad = with(l2, "39.9461 140.0 0.0 0.0 NaN 9.78");
    let e = open_err(bad);
    assert!(
        matches!(&e.kind, LogErrorKind::Header { key, message } if key.starts_with("line 2") && message.contains("not finite")),
        "{e}"
    );
}

/// The PSINS writer refuses what its format cannot carry instead of writing a wrong file.
#[test]
fn psins_writer_refuses_what_the_format_cannot_carry() {
    let mut h = header();
    h.table_axis_b = None;
    let mut gap = vec![record(0), record(2)];
    gap[1].t_s = 0.03;
    let mut flagged = vec![record(0)];
    flagged[0].sample.status = ImuStatus(ImuStatus::CRC_ERROR);
    let mut jitter = vec![record(0)];
    jitter[0].sample.dt_s = 0.0101;
    for (what, v) in [("gap", gap), ("flagged", flagged), ("period", jitter)] {
        let mut out = Vec::new();
        let mut w = PsinsWriter::new(&mut out, &h, PsinsScales::default(), false).unwrap();
        let r: Result<(), _> = v.iter().try_for_each(|r| w.write_record(r));
        assert!(r.is_err(), "{what}");
    }
}
