//! PNG figures without system fonts (filled in below).
