# observers
