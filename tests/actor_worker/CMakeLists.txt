# actor_worker unit tests
