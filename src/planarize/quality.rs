//! Quality figures of a panel mesh (DESIGN §4 "Quality").
