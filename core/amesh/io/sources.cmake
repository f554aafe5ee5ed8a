# Sources of core/amesh/io (owned by that concept).
