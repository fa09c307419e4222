"""One module per sensor update (PX4 ``aid_sources`` style): each builds H, residual and R, lets the
``StateHelper`` gate and apply it, and returns the new (x, P) with an ``UpdateRecord``."""
