#pragma once
// Private to the bench module: Ctrl-C during a batch.
namespace uneven::bench {

/// While alive, SIGINT asks the batch to stop: the first one lets the rows in flight finish, a
/// second one more than a second later ends the process at once (exit 130; tools such as
/// timeout(1) deliver one signal twice within microseconds). The previous handler comes back at
/// destruction.
class SigintScope {
 public:
  SigintScope();
  ~SigintScope();
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;

 private:
  void (*previous_)(int);
};

/// A stop was asked for (SIGINT, or request_stop()).
bool stop_requested();
/// Stops the batch as a first SIGINT would (e.g. after a write error).
void request_stop();

}  // namespace uneven::bench
