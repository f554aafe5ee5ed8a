# Sources of core/amesh/mesh (owned by that concept).
