// The solver ranks' search thread: the job runs beside the caller (or in
// result() when not threaded), its exception comes back from result(), and
// a second job is refused while one is held.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

#include "coupled/search_thread.hpp"

using namespace pilcfd::cfd;

TEST(SearchThread, RunsTheJobBesideTheCallerAndReturnsItsErrors) {
  for (bool threaded : {true, false}) {
    SearchThread t(threaded);
    std::atomic<int> ran{0};
    std::thread::id where;
    t.submit([&] {
      where = std::this_thread::get_id();
      ran = 1;
    });
    t.result();
    EXPECT_EQ(ran.load(), 1);
    EXPECT_EQ(where != std::this_thread::get_id(), threaded);
    EXPECT_FALSE(t.busy());
    t.submit([] { throw std::runtime_error("search failed"); });
    EXPECT_THROW(t.result(), std::runtime_error);
    t.submit([&] { ran = 2; });
    EXPECT_THROW(t.submit([] {}), std::logic_error);
    t.result();
    EXPECT_EQ(ran.load(), 2);
  }
}
