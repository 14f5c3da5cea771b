//! `sensor_msgs/Imu` bodies, decoded by hand (no ROS): the ROS 1 serialisation (packed,
//! little-endian) and ROS 2's CDR (a 4-byte encapsulation header, then fields aligned to
//! their size from the start of the data). Layout of the message (both): header (stamp
//! seconds and nanoseconds, `frame_id`), orientation (4 float64), its covariance (9),
//! `angular_velocity` (3), its covariance (9), `linear_acceleration` (3), its covariance (9).

/// One IMU message: the header stamp (ns since the epoch), the rates (rad/s) and the
/// specific force (m/s^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuSample {
    /// Header stamp, ns since the epoch (0 when the publisher left it unset).
    pub stamp_ns: i64,
    /// `angular_velocity` x, y, z in rad/s.
    pub gyro: [f64; 3],
    /// `linear_acceleration` x, y, z (specific force) in m/s^2.
    pub accel: [f64; 3],
}

/// The float64 fields after the header: 4 + 9 + 3 + 9 + 3 + 9.
const DOUBLES: usize = 37;

/// A little- or big-endian reader over a message body.
struct Reader<'a> {
    data: &'a [u8],
    at: usize,
    little: bool,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let bytes = self.data.get(self.at..self.at + N).ok_or_else(|| {
            format!(
                "the message ends at byte {} of {}",
                self.data.len(),
                self.at + N
            )
        })?;
        self.at += N;
        let mut out = [0u8; N];
        out.copy_from_slice(bytes);
        if !self.little {
            out.reverse();
        }
        Ok(out)
    }

    fn u32(&mut self) -> Result<u32, String> {
        self.take::<4>().map(u32::from_le_bytes)
    }

    fn f64(&mut self) -> Result<f64, String> {
        self.take::<8>().map(f64::from_le_bytes)
    }

    fn skip(&mut self, n: usize) -> Result<(), String> {
        if self.at + n > self.data.len() {
            return Err(format!(
                "the message ends at byte {} of {}",
                self.data.len(),
                self.at + n
            ));
        }
        self.at += n;
        Ok(())
    }

    /// Skips to the next multiple of `n` from `origin`.
    fn align(&mut self, origin: usize, n: usize) -> Result<(), String> {
        let rel = self.at - origin;
        self.skip((n - rel % n) % n)
    }

    fn doubles(&mut self) -> Result<[f64; DOUBLES], String> {
        let mut v = [0.0; DOUBLES];
        for x in &mut v {
            *x = self.f64()?;
        }
        Ok(v)
    }
}

fn sample(stamp_ns: i64, v: &[f64; DOUBLES]) -> ImuSample {
    // orientation 0..4, covariance 4..13, angular velocity 13..16, covariance 16..25,
    // linear acceleration 25..28.
    ImuSample {
        stamp_ns,
        gyro: [v[13], v[14], v[15]],
        accel: [v[25], v[26], v[27]],
    }
}

/// A ROS 1 `sensor_msgs/Imu` body.
pub fn ros1(data: &[u8]) -> Result<ImuSample, String> {
    let mut r = Reader {
        data,
        at: 0,
        little: true,
    };
    let _seq = r.u32()?;
    let sec = r.u32()?;
    let nsec = r.u32()?;
    let frame = r.u32()? as usize;
    r.skip(frame)?;
    let v = r.doubles()?;
    Ok(sample(i64::from(sec) * 1_000_000_000 + i64::from(nsec), &v))
}

/// A ROS 2 (CDR) `sensor_msgs/msg/Imu` body.
pub fn cdr(data: &[u8]) -> Result<ImuSample, String> {
    let head = data
        .get(..4)
        .ok_or("the message is shorter than its CDR header")?;
    let little = match head[1] {
        0x01 | 0x03 => true,
        0x00 | 0x02 => false,
        k => return Err(format!("unknown CDR encapsulation kind {k}")),
    };
    let mut r = Reader {
        data,
        at: 4,
        little,
    };
    let sec = r.u32()? as i32;
    let nsec = r.u32()?;
    let frame = r.u32()? as usize;
    r.skip(frame)?;
    r.align(4, 8)?;
    let v = r.doubles()?;
    Ok(sample(i64::from(sec) * 1_000_000_000 + i64::from(nsec), &v))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The message laid out by hand: stamp 12 s + 345 ns, frame "imu", field k = k.
    fn body(cdr: bool, frame: &str) -> Vec<u8> {
        let mut b = Vec::new();
        if cdr {
            b.extend([0, 1, 0, 0]);
            b.extend(12i32.to_le_bytes());
        } else {
            b.extend(7u32.to_le_bytes());
            b.extend(12u32.to_le_bytes());
        }
        b.extend(345u32.to_le_bytes());
        let mut name = frame.as_bytes().to_vec();
        if cdr {
            name.push(0);
        }
        b.extend((name.len() as u32).to_le_bytes());
        b.extend(name);
        if cdr {
            while (b.len() - 4) % 8 != 0 {
                b.push(0);
            }
        }
        for k in 0..DOUBLES {
            b.extend((k as f64).to_le_bytes());
        }
        b
    }

    #[test]
    fn both_serialisations_give_the_fields() {
        for frame in ["imu", "imu_link", ""] {
            let want = ImuSample {
                stamp_ns: 12_000_000_345,
                gyro: [13.0, 14.0, 15.0],
                accel: [25.0, 26.0, 27.0],
            };
            assert_eq!(ros1(&body(false, frame)).unwrap(), want);
            assert_eq!(cdr(&body(true, frame)).unwrap(), want);
        }
        // Cut short: an error saying where it ends, never a panic.
        let b = body(true, "imu");
        for n in [0, 3, 10, b.len() - 1] {
            let e = cdr(&b[..n]).unwrap_err();
            assert!(e.contains("shorter") || e.contains("ends at byte"), "{e}");
        }
        assert!(ros1(&body(false, "imu")[..50]).is_err());
    }
}
