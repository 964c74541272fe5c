"""The physics scene (pymunk): cables that wrap the obstacles, winches that drive the robot (docs/design.md §5)."""
