"""The duke case on a cheap lattice and coarse plates, shared by the tests
that need many runs of it (not a validation: 2Δx panels, 8 × 8 plates)."""

CHEAP_DUKE = {
    "lattice.panel_length": 0.02032,
    "A.wake_panels": 30,
    "B.wake_panels": 24,
    "C.wake_panels": 15,
    "A.mesh": [8, 8],
    "B.mesh": [8, 8],
    "C.mesh": [8, 8],
    "modes.component_modes": 6,
}
