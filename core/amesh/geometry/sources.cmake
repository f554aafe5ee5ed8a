# Sources of core/amesh/geometry (owned by that concept).
