"""Independent reference solutions used to check flexarm: other codes, exact solutions."""
