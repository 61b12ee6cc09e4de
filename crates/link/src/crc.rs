//! CRC-16/CCITT-FALSE, the check sequence of protocol v2.
//!
//! Parameters (Williams/Rocksoft model, as catalogued by Greg Cook's CRC
//! RevEng list): width 16, polynomial 0x1021 (x¹⁶ + x¹² + x⁵ + 1), initial
//! value 0xFFFF, no reflection in or out, final XOR 0x0000; check value
//! (CRC of the ASCII bytes `123456789`) 0x29B1.
//!
//! Why this polynomial: it has Hamming distance 4 for messages up to 32 751
//! bits, so every 1-, 2- and 3-bit error and every odd number of bit errors
//! and every burst up to 16 bits in a v2 frame (at most 8 kbit) is caught;
//! the thesis's 16-bit sum misses any reordering of bytes and many double
//! errors. It is table driven (256 entries built at compile time).

const POLY: u16 = 0x1021;

const TABLE: [u16; 256] = build_table();

const fn build_table() -> [u16; 256] {
    let mut table = [0u16; 256];
    let mut i = 0;
    while i < 256 {
        let mut crc = (i as u16) << 8;
        let mut bit = 0;
        while bit < 8 {
            crc = if crc & 0x8000 != 0 {
                (crc << 1) ^ POLY
            } else {
                crc << 1
            };
            bit += 1;
        }
        table[i] = crc;
        i += 1;
    }
    table
}

/// Running CRC-16/CCITT-FALSE over several slices.
#[derive(Debug, Clone, Copy)]
pub struct Crc16(u16);

impl Default for Crc16 {
    fn default() -> Self {
        Self::new()
    }
}

impl Crc16 {
    /// A fresh CRC (initial value 0xFFFF).
    pub const fn new() -> Self {
        Crc16(0xFFFF)
    }

    /// Feed bytes.
    pub fn update(&mut self, bytes: &[u8]) {
        let mut crc = self.0;
        for &b in bytes {
            crc = (crc << 8) ^ TABLE[usize::from((crc >> 8) as u8 ^ b)];
        }
        self.0 = crc;
    }

    /// The CRC of everything fed so far.
    pub const fn value(self) -> u16 {
        self.0
    }
}

/// CRC-16/CCITT-FALSE of one slice.
pub fn crc16(bytes: &[u8]) -> u16 {
    let mut c = Crc16::new();
    c.update(bytes);
    c.value()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_value_of_the_catalogue() {
        assert_eq!(crc16(b"123456789"), 0x29B1);
    }

    #[test]
    fn empty_input_is_the_initial_value() {
        assert_eq!(crc16(&[]), 0xFFFF);
    }

    #[test]
    fn table_agrees_with_bitwise_definition() {
        fn bitwise(bytes: &[u8]) -> u16 {
            let mut crc: u16 = 0xFFFF;
            for &b in bytes {
                crc ^= u16::from(b) << 8;
                for _ in 0..8 {
                    crc = if crc & 0x8000 != 0 {
                        (crc << 1) ^ 0x1021
                    } else {
                        crc << 1
                    };
                }
            }
            crc
        }
        let data: Vec<u8> = (0..=255u8)
            .chain((0..100u8).map(|i| i.wrapping_mul(7)))
            .collect();
        assert_eq!(crc16(&data), bitwise(&data));
    }

    #[test]
    fn incremental_equals_one_shot() {
        let mut c = Crc16::new();
        c.update(b"1234");
        c.update(b"56789");
        assert_eq!(c.value(), 0x29B1);
    }

    #[test]
    fn catches_swapped_bytes_that_a_sum_misses() {
        assert_ne!(crc16(&[1, 2, 3]), crc16(&[2, 1, 3]));
    }
}
