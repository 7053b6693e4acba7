"""What every middleway package shares (Python side): paths to launch/ and bags/, and the check
that a .cfg or yaml default agrees with the core struct's default."""
