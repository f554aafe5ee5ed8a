# Sources of core/amesh/generate (owned by that concept).
