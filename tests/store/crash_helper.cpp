// crash_helper.cpp: store_crash_helper, a child that streams fixes into a fix_writer until it is
// killed (SIGKILL by crash_test). It prints "s SEQ" after each submit and "d N" with the number of
// fixes known durable (committed, or in the journal and fsynced).
// Usage: store_crash_helper DB_URL|- JOURNAL_DIR QUEUE_CAPACITY PERIOD_US
#include "service/store/fix_writer.hpp"
#include "tests/store/test_support.hpp"

#include <cstdio>
#include <string>
#include <thread>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: store_crash_helper DB_URL|- JOURNAL_DIR CAPACITY PERIOD_US\n");
    return 2;
  }
  const std::string url = argv[1];
  gyrorts::service::store::writer_options o;
  o.db_url = url == "-" ? std::string() : url;
  o.journal_dir = argv[2];
  o.srid = 4549;
  o.queue_capacity = std::stoul(argv[3]);
  o.batch_rows = std::max<std::size_t>(1, o.queue_capacity / 2);
  o.batch_interval = std::chrono::milliseconds(20);
  o.reconnect_interval = std::chrono::milliseconds(200);
  const auto period = std::chrono::microseconds(std::stol(argv[4]));
  gyrorts::service::store::fix_writer w(o);
  auto next = std::chrono::steady_clock::now();
  for (std::int64_t seq = 1;; ++seq) {
    w.submit(gyrorts::store_test::make_fix("st-crash", seq));
    std::printf("s %lld\n", static_cast<long long>(seq));
    if (seq % 10 == 0) {
      const auto s = w.stats();
      std::printf("d %llu\n", static_cast<unsigned long long>(s.rows_committed + s.journal_synced));
    }
    std::fflush(stdout);
    next += period;
    std::this_thread::sleep_until(next);
  }
}
