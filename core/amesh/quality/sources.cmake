# Sources of core/amesh/quality (owned by that concept).
