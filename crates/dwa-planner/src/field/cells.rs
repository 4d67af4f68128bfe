//! The storage of a cell's list: the obstacle squares as `i8` offsets in four inline
//! slots ([`CellList`]), with longer lists continued in a side table.

/// An obstacle square by cell index; `-1` and `width` / `height` are the border ring.
pub(super) type Square = [i16; 2];

/// Slots per cell in the inline list.
pub(super) const SLOTS: usize = 4;

/// How the inline part of a cell's list is stored ([`CellList`]; a trait, so that another
/// layout can be measured against it). Unused slots repeat slot 0.
pub(super) trait Slots: Copy + Default {
    /// The list of a cell with no obstacle within the radius.
    const EMPTY: Self;
    /// The list of cell (i, j) with `squares` in its slots (`overflows`: the last slot marks
    /// a list that continues in the side table).
    fn from_squares(squares: &[Square; SLOTS], overflows: bool, i: i32, j: i32) -> Self;
    /// The list of cell (i, j) holding the squares at `offsets` from it (at most four cells
    /// away: the window builders' reach).
    fn from_offsets(offsets: &[[i8; 2]; SLOTS], i: i32, j: i32) -> Self;
    /// Whether the list continues in the side table.
    fn overflows(&self) -> bool;
    /// The squares held inline by the list of cell (i, j), with repeats.
    fn inline_squares(&self, i: i32, j: i32) -> Vec<Square>;
}

/// The inline part of `list` for cell (i, j), and the rest when it does not fit.
pub(super) fn pack<P: Slots>(list: &[Square], i: i32, j: i32) -> (P, Option<Box<[Square]>>) {
    let Some(&first) = list.first() else {
        return (P::EMPTY, None);
    };
    let mut slots = [first; SLOTS];
    let overflows = list.len() > SLOTS;
    let inline = if overflows { SLOTS - 1 } else { list.len() };
    slots[..inline].copy_from_slice(&list[..inline]);
    let packed = P::from_squares(&slots, overflows, i, j);
    (packed, overflows.then(|| list[inline..].into()))
}

/// Number of distinct squares held inline.
pub(super) fn inline_len<P: Slots>(list: &P, i: i32, j: i32) -> usize {
    let mut squares = list.inline_squares(i, j);
    squares.sort_unstable();
    squares.dedup();
    squares.len()
}

/// The candidate squares of one cell as offsets from the cell, interleaved (`da0, db0, da1,
/// db1, …`). 8 bytes a cell (32 MB for a 2000² grid): the build writes each in one store and
/// the query widens the bytes to `f64` pairs with a few vector instructions. Offsets reach
/// at most [`MAX_RADIUS_CELLS`] + 1 cells, which an `i8` holds beside the two markers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(8))]
pub(super) struct CellList(pub(super) [i8; 2 * SLOTS]);

/// Slot value of a list with no obstacle within the radius: a square 127 or more cells away
/// on each axis from any point of the cell (squared: ≥ 32 258), farther than any radius²
/// (≤ 14 400) and than any listed square from any point of its cell.
pub(super) const LIST_FAR: i8 = i8::MIN;
/// Value of the last slot of a list that continues in the side table (as far as `LIST_FAR`,
/// less one cell).
pub(super) const LIST_OVERFLOW: i8 = i8::MIN + 1;

impl Slots for CellList {
    const EMPTY: Self = Self([LIST_FAR; 2 * SLOTS]);

    #[inline(always)]
    fn from_offsets(offsets: &[[i8; 2]; SLOTS], _i: i32, _j: i32) -> Self {
        let mut s = [0; 2 * SLOTS];
        s.copy_from_slice(offsets.as_flattened());
        Self(s)
    }

    #[inline(always)]
    fn from_squares(squares: &[Square; SLOTS], overflows: bool, i: i32, j: i32) -> Self {
        let mut s = [0; 2 * SLOTS];
        for (k, &[a, b]) in squares.iter().enumerate() {
            // In range: lists hold squares within the radius (module docs).
            s[2 * k] = (i32::from(a) - i) as i8;
            s[2 * k + 1] = (i32::from(b) - j) as i8;
        }
        if overflows {
            s[2 * SLOTS - 2] = LIST_OVERFLOW;
            s[2 * SLOTS - 1] = LIST_OVERFLOW;
        }
        Self(s)
    }

    #[inline(always)]
    fn overflows(&self) -> bool {
        self.0[2 * SLOTS - 2] == LIST_OVERFLOW
    }

    fn inline_squares(&self, i: i32, j: i32) -> Vec<Square> {
        let used = if self.0[0] == LIST_FAR {
            0
        } else if self.overflows() {
            SLOTS - 1
        } else {
            SLOTS
        };
        (0..used)
            .map(|k| {
                let a = i + i32::from(self.0[2 * k]);
                let b = j + i32::from(self.0[2 * k + 1]);
                [a as i16, b as i16]
            })
            .collect()
    }
}
