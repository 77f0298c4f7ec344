//! Drivers over embedded-hal 1.0: the navigation IMU, the absolute encoder, the table drive.
//!
//! Each is generic over the bus or pin traits, returns one typed error per failure, and
//! holds no state that a failed transaction could corrupt: after any error the next call
//! starts clean, so the real-time loop simply counts the error and carries on.

pub mod encoder;
pub mod imu;
pub mod motor;
pub mod tick;
pub mod wait;

/// CRC-16/IBM-3740 (often called CCITT-FALSE: poly 0x1021, init 0xFFFF), the IMU frame's CRC.
pub(crate) const CRC16: crc::Crc<u16> = crc::Crc::<u16>::new(&crc::CRC_16_IBM_3740);
/// CRC-8/AUTOSAR (poly 0x2F, init and xorout 0xFF), the encoder frame's CRC.
pub(crate) const CRC8: crc::Crc<u8> = crc::Crc::<u8>::new(&crc::CRC_8_AUTOSAR);
